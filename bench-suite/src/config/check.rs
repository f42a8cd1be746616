//! The rules an experiment file and each of its runs must keep, checked
//! before anything trains; each error is located at its field's line.
use super::schema::{DeviceKind, RunSpec};
use super::{ConfigError, Experiment};
use crate::agents::AlgorithmConfig;
pub use crate::agents::d4pg::{MAX_ACTORS, MAX_ATOMS};
use crate::names;
use envs::TaskId;

/// The largest replay buffer a run may ask for, in bytes.
const MAX_REPLAY_BYTES: f64 = 16.0 * (1u64 << 30) as f64;

// Bounds on every size a run allocates or loops over, checked before it
// trains, so that a typo costs an error and not a machine: far above anything
// the paper or a workstation sweep asks for, far below what would exhaust one.
/// Training steps: 100 times the paper's longest run (1M steps).
pub const MAX_STEPS: u64 = 100_000_000;
/// Evaluation episodes per evaluation (evaluation seeds are `seed·1000 + j`).
pub const MAX_EVAL_EPISODES: usize = 1000;
/// A run's seed: its evaluation episodes' seeds (`10⁶ + seed·1000 + j`,
/// [`crate::runner::eval_seed`]) stay below the fresh re-evaluation's (`10⁹ + …`).
pub const MAX_SEED: u64 = 99_999;
/// Gradient-update batch.
pub const MAX_BATCH: usize = 65_536;
/// Hidden layer width.
pub const MAX_WIDTH: i64 = 16_384;
/// Hidden layers.
pub const MAX_LAYERS: usize = 16;
/// The wave task's steps per episode.
pub const MAX_EPISODE_LENGTH: usize = 1_000_000;

impl Experiment {
    /// Range checks on one resolved run: every number a run would choke on,
    /// located at the first line of the field's key. `group` names where the
    /// settings came from (defaults, the group's settings, the profile).
    pub(super) fn check_run(&self, spec: &RunSpec, profile: Option<&str>) -> Result<(), ConfigError> {
        let origin = match profile {
            Some(p) => format!("group `{}` under profile `{p}`", spec.group),
            None => format!("group `{}`", spec.group),
        };
        // Located at the first line of the key, looked up under the given sections in turn
        // (e.g. `grad_caps`, then `lambda_t`), or at the key's first line anywhere.
        let fail = |keys: &[&str], path: String, what: String| {
            Err(self.invalid_at_keys(&self.text, keys, path, format!("{what} (the value {origin} gets from defaults, its settings and the profile)")))
        };
        let alg = spec.algorithm.kind().name();
        if spec.task == envs::TaskId::CarRacing && !matches!(spec.algorithm, AlgorithmConfig::Sac(_)) {
            // Only SAC has a pixel encoder (agents::pixel_sac); the paper runs SAC alone on Gym.
            return fail(
                &["groups", &spec.group, "algorithms"],
                format!("groups.{}.algorithms", spec.group),
                format!("`car_racing` observes pixels, and only `sac` has a pixel encoder (not `{alg}`)"),
            );
        }
        if spec.regulariser.changes_the_actor() && (!matches!(spec.algorithm, AlgorithmConfig::Sac(_)) || spec.task == envs::TaskId::CarRacing) {
            // A method's head and Polyak copy are built into the state-based SAC actor only (ASAP's source is SAC).
            let label = spec.regulariser.kind().paper_label();
            return fail(
                &["groups", &spec.group, "regularisers"],
                format!("groups.{}.regularisers", spec.group),
                format!(
                    "`{}` adds a head and a Polyak copy to the actor, which only `sac` on state observations has (not `{alg}` on `{}`: {label})",
                    spec.regulariser.kind().name(),
                    spec.task
                ),
            );
        }
        for (key, v, min, max, why) in [
            ("steps", spec.steps, 1, MAX_STEPS, "100 times the paper's longest run"),
            ("eval_every", spec.eval_every, 1, u64::MAX, ""),
            (
                "eval_episodes",
                spec.eval_episodes as u64,
                1,
                MAX_EVAL_EPISODES as u64,
                "evaluation seeds are `seed·1000 + episode`: more would reuse the next seed's",
            ),
        ] {
            if v < min {
                return fail(&[key], key.into(), format!("`{key}` is {v}: it must be at least {min}"));
            }
            if v > max {
                return fail(&[key], key.into(), format!("`{key}` is {v}: at most {max} ({why})"));
            }
        }
        if spec.seed > MAX_SEED {
            return fail(
                &["seeds"],
                "seeds".into(),
                format!(
                    "seed {} is too large: at most {MAX_SEED} (evaluation seeds are `10⁶ + seed·1000 + episode`, below the fresh re-evaluation's `10⁹ + …`)",
                    spec.seed
                ),
            );
        }
        let batch = spec.algorithm.batch_size();
        if batch == 0 {
            return fail(&[alg, "batch_size"], format!("{alg}.batch_size"), "`batch_size` is 0".into());
        }
        if batch > MAX_BATCH {
            return fail(&[alg, "batch_size"], format!("{alg}.batch_size"), format!("`batch_size` is {batch}: at most {MAX_BATCH}"));
        }
        if spec.buffer_size < batch {
            return fail(&["buffer_size"], "buffer_size".into(), format!("`buffer_size` {} is smaller than the batch ({batch})", spec.buffer_size));
        }
        let bytes = spec.replay_bytes();
        if bytes > MAX_REPLAY_BYTES {
            return fail(
                &["buffer_size"],
                "buffer_size".into(),
                format!(
                    "`buffer_size` {} would take {:.0} GiB of memory on {} (at most {:.0} GiB)",
                    spec.buffer_size,
                    bytes / (1u64 << 30) as f64,
                    spec.task.name(),
                    MAX_REPLAY_BYTES / (1u64 << 30) as f64
                ),
            );
        }
        if let Some(w) = spec.algorithm.hidden().iter().find(|w| **w < 1 || **w > MAX_WIDTH) {
            return fail(&[alg, "hidden"], format!("{alg}.hidden"), format!("a hidden width of {w}: widths must be at least 1 and at most {MAX_WIDTH}"));
        }
        if spec.algorithm.hidden().len() > MAX_LAYERS {
            return fail(&[alg, "hidden"], format!("{alg}.hidden"), format!("{} hidden layers: at most {MAX_LAYERS}", spec.algorithm.hidden().len()));
        }
        if let Err(e) = spec.algorithm.check() {
            return fail(&[alg, e.key], format!("{alg}.{}", e.key), e.message);
        }
        let reg = spec.regulariser.kind().name();
        if let Err(e) = spec.regulariser.check() {
            return fail(&[reg, e.key], format!("{reg}.{}", e.key), e.message);
        }
        if let Some(l) = spec.regulariser.lambda_t().filter(|l| !(l.is_finite() && *l >= 0.0)) {
            let group_axis = self.file.groups.get(&spec.group).is_some_and(|g| g.lambda_t.is_some());
            let keys = if group_axis { ["groups", spec.group.as_str(), "lambda_t"].to_vec() } else { [reg, "lambda_t"].to_vec() };
            return fail(&keys, "lambda_t".into(), format!("λ_T is {l}: it must be finite and at least 0"));
        }
        if spec.record_episodes > spec.eval_episodes {
            return fail(
                &["record_episodes"],
                "record_episodes".into(),
                format!("`record_episodes` is {}: at most the {} evaluation episodes can be recorded", spec.record_episodes, spec.eval_episodes),
            );
        }
        if matches!(spec.task, TaskId::WaveSquare | TaskId::WaveCosine) {
            let w = &spec.task_params.wave;
            let wave: [(&str, bool, String); 4] = [
                ("amplitude", w.amplitude.is_finite() && w.amplitude > 0.0, format!("`amplitude` is {}: it must be positive and finite", w.amplitude)),
                ("period", w.period >= 2, format!("`period` is {}: a wave needs at least 2 steps per period", w.period)),
                (
                    "episode_length",
                    (1..=MAX_EPISODE_LENGTH).contains(&w.episode_length),
                    format!("`episode_length` is {}: it must be at least 1 and at most {MAX_EPISODE_LENGTH}", w.episode_length),
                ),
                (
                    "action_bound",
                    w.action_bound.is_finite() && w.action_bound > 0.0,
                    format!("`action_bound` is {}: it must be positive and finite", w.action_bound),
                ),
            ];
            if let Some((key, _, what)) = wave.into_iter().find(|(_, ok, _)| !ok) {
                return fail(&["wave", key], format!("tasks.wave.{key}"), what);
            }
        }
        if spec.task == TaskId::CarRacing {
            let c = &spec.task_params.car_racing;
            let car: [(&str, bool, String); 2] = [
                (
                    "action_repeat",
                    (1..=100).contains(&c.action_repeat),
                    format!("`action_repeat` is {}: it must be at least 1 and at most 100", c.action_repeat),
                ),
                ("frame_stack", (1..=16).contains(&c.frame_stack), format!("`frame_stack` is {}: it must be at least 1 and at most 16", c.frame_stack)),
            ];
            if let Some((key, _, what)) = car.into_iter().find(|(_, ok, _)| !ok) {
                return fail(&["car_racing", key], format!("tasks.car_racing.{key}"), what);
            }
        }
        if spec.id.len() > names::MAX_RUN_ID_LEN {
            return fail(
                &["groups", &spec.group],
                format!("groups.{}", spec.group),
                format!(
                    "the run id `{}…` has {} characters: its files' names would pass the 255 bytes a file name may have (at most {}; λ_T is written out in full)",
                    &spec.id[..40],
                    spec.id.len(),
                    names::MAX_RUN_ID_LEN
                ),
            );
        }
        if spec.device == DeviceKind::Cuda && !tch::Cuda::is_available() {
            return fail(&["device"], "device".into(), "`device: cuda`, but no CUDA device is usable here (the set-up fetches libtorch's CPU part)".into());
        }
        Ok(())
    }

    pub(super) fn validate(&self, text: &str) -> Result<(), ConfigError> {
        // Names become folder and file names (`names`): plain names only, so
        // that no file is ever written outside the folder it belongs in.
        if let Err(why) = names::check(&self.file.experiment) {
            return Err(self.invalid_at_key(text, "experiment", "experiment".into(), format!("{why}: it names the results folder")));
        }
        for name in self.file.profiles.keys() {
            if let Err(why) = names::check(name) {
                return Err(self.invalid_at_keys(
                    text,
                    &["profiles", name],
                    format!("profiles.{name}"),
                    format!("{why}: it names its results and report folders"),
                ));
            }
        }
        for (section, named) in [
            ("tables", self.file.tables.iter().map(|t| t.name.as_str()).collect::<Vec<_>>()),
            ("figures", self.file.figures.iter().map(|f| f.name.as_str()).collect()),
        ] {
            for (i, name) in named.iter().enumerate() {
                if let Err(why) = names::check(name) {
                    return Err(self.invalid_at_named(text, section, name, format!("{section}[{i}].name"), format!("{why}: it names the report's files")));
                }
                if named[..i].contains(name) {
                    return Err(self.invalid_at_named_nth(
                        text,
                        section,
                        name,
                        2,
                        format!("{section}[{i}].name"),
                        format!("`{name}` names two {section}: the second would overwrite the first"),
                    ));
                }
            }
        }
        for (name, g) in self.file.groups.iter() {
            if let Err(why) = names::check(name) {
                return Err(self.invalid_at_key(text, name, format!("groups.{name}"), format!("{why}: it is part of every result file's name")));
            }
            // A repeated entry would give two runs one id (one result file).
            if let Some(t) = g.tasks.iter().enumerate().find(|(i, t)| g.tasks[..*i].iter().any(|u| u.value == t.value)).map(|(_, t)| t) {
                return Err(self.invalid(Some(&t.referenced), format!("groups.{name}.tasks"), format!("`{}` is listed twice", t.value)));
            }
            let twice = |names: Vec<&'static str>| names.iter().enumerate().find(|(i, n)| names[..*i].contains(n)).map(|(_, n)| *n);
            for (axis, repeated) in [
                ("algorithms", twice(g.algorithms.iter().map(|a| a.name()).collect())),
                ("regularisers", twice(g.regularisers.iter().map(|r| r.name()).collect())),
            ] {
                if let Some(n) = repeated {
                    return Err(self.invalid_at_keys(text, &["groups", name, axis], format!("groups.{name}.{axis}"), format!("`{n}` is listed twice")));
                }
            }
            for (axis, empty) in [
                ("tasks", g.tasks.is_empty()),
                ("algorithms", g.algorithms.is_empty()),
                ("regularisers", g.regularisers.is_empty()),
                ("seeds", g.seeds.is_empty()),
            ] {
                if empty {
                    return Err(self.invalid_at_key(
                        text,
                        name,
                        format!("groups.{name}.{axis}"),
                        format!("`{axis}` is empty: the group would expand to no runs"),
                    ));
                }
            }
        }
        let refs =
            self.file.tables.iter().flat_map(|t| std::iter::once(&t.group).chain(&t.more_groups).chain(&t.column_groups).map(move |g| ("tables", &t.name, g)));
        let refs = refs.chain(self.file.figures.iter().flat_map(|f| std::iter::once(&f.group).chain(&f.more_groups).map(move |g| ("figures", &f.name, g))));
        for (section, name, group) in refs {
            if self.file.groups.get(group).is_none() {
                return Err(self.invalid_at_reference(
                    text,
                    section,
                    name,
                    group,
                    format!("{section}.{name}.group"),
                    format!("no group named `{group}` (groups: {})", self.file.groups.keys().cloned().collect::<Vec<_>>().join(", ")),
                ));
            }
        }
        // A table's `algorithms` filter names algorithms of its `group` (whose rows come first and
        // whose tasks are its columns); a figure's, algorithms of any of its groups.
        let no_more: &[String] = &[];
        let filters = self.file.tables.iter().map(|t| ("tables", "table's group", &t.name, &t.group, no_more, &t.algorithms));
        let filters =
            filters.chain(self.file.figures.iter().map(|f| ("figures", "figure's groups", &f.name, &f.group, f.more_groups.as_slice(), &f.algorithms)));
        for (section, whose, name, group, more_groups, algorithms) in filters {
            let groups = || std::iter::once(group).chain(more_groups).filter_map(|g| self.file.groups.get(g));
            if let Some(alg) = algorithms.iter().flatten().find(|a| !groups().any(|g| g.algorithms.contains(a))) {
                let would = if section == "tables" { "show no row" } else { "draw nothing" };
                return Err(self.invalid_at_reference(
                    text,
                    section,
                    name,
                    alg.name(),
                    format!("{section}.{name}.algorithms"),
                    format!("`{}` is not an algorithm of the {whose}, so it would {would}", alg.name()),
                ));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    use super::*;

    fn error(text: &str, profile: Option<&str>) -> (u64, String, String) {
        let err = Experiment::parse(Path::new("x.yaml"), text).and_then(|e| e.expand(profile).map(|_| ())).unwrap_err();
        match err {
            ConfigError::Invalid { line, path, message, .. } => (line, path, message),
            other => panic!("{other}"),
        }
    }

    const GROUP: &str = "groups:\n  g:\n    tasks: [wave_cosine]\n    algorithms: [sac]\n    regularisers: [caps]\n    seeds: [0]\n";

    #[test]
    fn a_figure_of_an_algorithm_its_groups_lack_is_located_at_the_name() {
        let text = format!("experiment: x\n{GROUP}figures:\n  - {{name: f, kind: learning_curves, group: g, algorithms: [td3]}}\n");
        let err = Experiment::parse(Path::new("x.yaml"), &text).unwrap_err();
        match err {
            ConfigError::Invalid { line, column, path, message, .. } => {
                assert_eq!((line, column, path.as_str()), (9, 61, "figures.f.algorithms"), "{message}");
                assert!(message.contains("`td3` is not an algorithm of the figure's groups"), "{message}");
            }
            other => panic!("{other}"),
        }
        let fine = format!("experiment: x\n{GROUP}figures:\n  - {{name: f, kind: learning_curves, group: g, algorithms: [sac]}}\n");
        assert!(Experiment::parse(Path::new("x.yaml"), &fine).is_ok());
    }

    #[test]
    fn a_value_a_profile_supplies_is_located_at_the_profiles_line() {
        let text = format!("experiment: x\ndefaults:\n  steps: 100\n{GROUP}profiles:\n  bad:\n    eval_episodes: 0\n");
        let (line, path, message) = error(&text, Some("bad"));
        assert_eq!((line, path.as_str()), (12, "eval_episodes"));
        assert!(message.contains("must be at least 1") && message.contains("under profile `bad`"), "{message}");
    }

    #[test]
    fn a_typed_value_is_located_at_itself_in_whichever_section_supplies_it() {
        // The same bad learning rate from the defaults, a group's settings and a profile.
        let defaults = format!("experiment: x\ndefaults:\n  sac: {{actor_lr: 0.0}}\n{GROUP}");
        let (line, path, message) = error(&defaults, None);
        assert_eq!((line, path.as_str()), (3, "defaults.sac.actor_lr"));
        assert!(message.contains("0 is not a learning rate: it must be positive and finite"), "{message}");
        let group = format!("experiment: x\n{GROUP}    settings:\n      sac:\n        tau: 1.5\n");
        let (line, path, _) = error(&group, None);
        assert_eq!((line, path.as_str()), (10, "groups.g.settings.sac.tau"));
        let profile = format!("experiment: x\n{GROUP}profiles:\n  bad:\n    sac: {{gamma: -1.0}}\n");
        // A profile names each setting itself, so the reader locates the value and its whole path.
        let (line, path, message) = error(&profile, Some("bad"));
        assert_eq!((line, path.as_str()), (10, "profiles.bad.sac.gamma"));
        assert!(message.contains("-1 is not in (0, 1]"), "{message}");
        let block = format!("experiment: x\n{GROUP}profiles:\n  bad:\n    steps: 10\n    sac:\n      critic_lr: -1.0\n");
        let (line, path, _) = error(&block, Some("bad"));
        assert_eq!((line, path.as_str()), (12, "profiles.bad.sac.critic_lr"));
        let unknown = format!("experiment: x\n{GROUP}profiles:\n  bad:\n    stpes: 10\n");
        let (line, path, message) = error(&unknown, Some("bad"));
        assert_eq!((line, path.as_str()), (10, "profiles.bad.stpes"), "{message}");
        let twice = format!("experiment: x\n{GROUP}profiles:\n  bad:\n    lambda_t: [0.5, 0.5]\n");
        let (line, path, message) = error(&twice, Some("bad"));
        assert_eq!((line, path.as_str()), (10, "profiles.bad.lambda_t"));
        assert!(message.starts_with("0.5 is listed twice: two runs would share one id\n  --> x.yaml:10:15"), "{message}");
    }

    #[test]
    fn bounds_refuse_a_seed_above_the_evaluation_seeds_room_and_a_negative_lambda() {
        let seed = GROUP.replace("seeds: [0]", "seeds: [100000]");
        let (line, path, message) = error(&format!("experiment: x\n{seed}"), None);
        assert_eq!((line, path.as_str()), (7, "seeds"));
        assert!(message.contains(&format!("at most {MAX_SEED}")), "{message}");
        let (line, path, message) = error(&format!("experiment: x\ndefaults:\n  caps: {{lambda_t: -1.0}}\n{GROUP}"), None);
        assert_eq!((line, path.as_str()), (3, "lambda_t"));
        assert!(message.contains("λ_T is -1"), "{message}");
    }

    #[test]
    fn a_replay_buffer_above_its_bound_is_refused_before_it_is_allocated() {
        // wave_cosine: 2 observations of 3 f32 values, 1 action: (24 + 16 + 48) bytes a transition.
        let spec = Experiment::parse(Path::new("x.yaml"), &format!("experiment: x\n{GROUP}")).unwrap().expand(None).unwrap().remove(0);
        let per_transition = spec.replay_bytes() / spec.buffer_size as f64;
        let shape = spec.task.shape();
        assert_eq!(per_transition, (2 * shape.obs_dim * 4 + (shape.act_dim + 3) * 4 + 48) as f64);
        let over = (MAX_REPLAY_BYTES / per_transition) as u64 + 1;
        let (_, path, message) = error(&format!("experiment: x\ndefaults:\n  buffer_size: {over}\n{GROUP}"), None);
        assert_eq!(path, "buffer_size");
        assert!(message.contains("GiB of memory"), "{message}");
    }
}
