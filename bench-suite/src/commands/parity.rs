//! The commands the parity scripts drive (`scripts/parity.py`): a task or
//! CarRacing stepped with given actions, initial states, tracks; each writes
//! JSON lines through [`write_lines`].
use std::path::Path;
use std::process::ExitCode;

use anyhow::Context;

use crate::cli::{CarRacingRolloutArgs, CarRacingTrackArgs, InitStatesArgs, RolloutArgs};

/// Replays actions in one task.
pub fn rollout(args: RolloutArgs) -> anyhow::Result<ExitCode> {
    let RolloutArgs { task, seed, actions, out } = args;
    let task = parse_task(&task)?;
    let text = std::fs::read_to_string(&actions).with_context(|| format!("reading {}", actions.display()))?;
    // JSON has no NaN: `null` stands for it (how a divergence is provoked).
    let actions: Vec<Vec<Option<f64>>> =
        serde_json::from_str(&text).with_context(|| format!("{}: expected a JSON array of action arrays (numbers, or null for NaN)", actions.display()))?;
    let actions: Vec<Vec<f64>> = actions.into_iter().map(|a| a.into_iter().map(|x| x.unwrap_or(f64::NAN)).collect()).collect();
    let mut env = envs::make(task, &envs::TaskParams::default())?;
    let dim = env.action_spec().dim();
    if let Some((i, a)) = actions.iter().enumerate().find(|(_, a)| a.len() != dim) {
        anyhow::bail!("action {i} has {} values; {task} takes {dim}", a.len());
    }
    let obs = env.reset(seed);
    let mut lines = vec![serde_json::json!({"init": env.state(), "obs": obs}).to_string()];
    for a in &actions {
        let s = env.step(a);
        lines.push(serde_json::json!({"obs": s.obs, "reward": s.reward, "terminated": s.terminated, "truncated": s.truncated}).to_string());
        if s.terminated || s.truncated {
            break;
        }
    }
    write_lines(&out, &lines)?;
    outln!("{}: {} steps of {task} from seed {seed}", out.display(), lines.len() - 1);
    Ok(ExitCode::SUCCESS)
}

/// Writes the initial states of seeds `0..seeds`.
pub fn init_states(args: InitStatesArgs) -> anyhow::Result<ExitCode> {
    let InitStatesArgs { task, seeds, out } = args;
    let task = parse_task(&task)?;
    let mut env = envs::make(task, &envs::TaskParams::default())?;
    let lines: Vec<String> = (0..seeds)
        .map(|seed| {
            let obs = env.reset(seed);
            serde_json::json!({"seed": seed, "init": env.state(), "obs": obs}).to_string()
        })
        .collect();
    write_lines(&out, &lines)?;
    outln!("{}: {seeds} initial states of {task}", out.display());
    Ok(ExitCode::SUCCESS)
}

/// Writes CarRacing's tracks of seeds `0..seeds`.
pub fn car_racing_track(args: CarRacingTrackArgs) -> anyhow::Result<ExitCode> {
    let CarRacingTrackArgs { seeds, out } = args;
    use envs::car_racing::{numpy_rng::NumpyRng, track};
    let lines: Vec<String> = (0..seeds)
        .map(|seed| {
            let t = track::generate(&mut NumpyRng::new(u128::from(seed)));
            // Road tiles and kerbs in the order gymnasium appends them to `road_poly`.
            let mut polygons = Vec::new();
            for (i, tile) in t.tiles.iter().enumerate() {
                polygons.push(serde_json::json!({"kind": "tile", "vertices": tile}));
                for k in t.kerbs.iter().filter(|k| k.tile == i) {
                    polygons.push(serde_json::json!({"kind": if k.red { "red" } else { "white" }, "vertices": k.vertices}));
                }
            }
            let points: Vec<[f64; 4]> = t.points.iter().map(|p| [p.alpha, p.beta, p.x, p.y]).collect();
            serde_json::json!({"seed": seed, "attempts": t.attempts, "checkpoints": t.checkpoints, "track": points, "polygons": polygons}).to_string()
        })
        .collect();
    write_lines(&out, &lines)?;
    outln!("{}: CarRacing tracks of seeds 0..{seeds}", out.display());
    Ok(ExitCode::SUCCESS)
}

/// Drives CarRacing with given actions.
pub fn car_racing_rollout(args: CarRacingRolloutArgs) -> anyhow::Result<ExitCode> {
    let CarRacingRolloutArgs { seed, actions, out, frames } = args;
    let text = std::fs::read_to_string(&actions).with_context(|| format!("reading {}", actions.display()))?;
    let actions: Vec<[f64; 3]> = serde_json::from_str(&text).with_context(|| format!("{}: expected an array of [steer, gas, brake]", actions.display()))?;
    let mut env = envs::car_racing::CarRacing::new(seed);
    let mut lines = vec![serde_json::json!({"init": env.car_state()}).to_string()];
    let mut pixels = envs::car_racing::render::render(&env);
    for action in actions {
        let o = env.step(action);
        if frames.is_some() {
            pixels.extend(envs::car_racing::render::render(&env));
        }
        lines.push(
                serde_json::json!({"state": env.car_state(), "reward": o.reward, "terminated": o.terminated, "truncated": o.truncated, "tiles_visited": env.tiles_visited()})
                    .to_string(),
            );
        if o.terminated || o.truncated {
            break;
        }
    }
    write_lines(&out, &lines)?;
    if let Some(frames) = &frames {
        bench_suite::results::write_atomic(frames, &pixels)?;
    }
    outln!("{}: {} CarRacing steps on the track of seed {seed}", out.display(), lines.len() - 1);
    Ok(ExitCode::SUCCESS)
}

/// One JSON value a line, written atomically.
fn write_lines(out: &Path, lines: &[String]) -> anyhow::Result<()> {
    bench_suite::results::write_atomic(out, (lines.join("\n") + "\n").as_bytes())
}

fn parse_task(name: &str) -> anyhow::Result<envs::TaskId> {
    serde_json::from_value(serde_json::Value::String(name.to_owned()))
        .map_err(|_| anyhow::anyhow!("unknown task `{name}` (tasks: {})", envs::TaskId::ALL.map(|t| t.name()).join(", ")))
}
