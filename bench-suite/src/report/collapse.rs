//! Collapsed runs: a policy that holds one action and earns little for it.
//!
//! A smoothness term can win by stopping the agent: on walker-run, SAC with
//! CAPS or Grad-CAPS at `λ_T = 1` holds one constant action from early in
//! training, lies on the floor, and scores the lowest fluctuation of the
//! table. Such a cell is not smoother behaviour, it is no behaviour, so the
//! report marks it and keeps it out of every smoothness comparison (the
//! fluctuation ranking, its probability of improvement, the claims audit's
//! smoothness verdicts). The rule is fixed here, before the runs it judges,
//! and stated in the legend:
//!
//! a run collapsed when its evaluated policy's action fluctuation (mean
//! `‖a_t − a_{t−1}‖₂`, actions in `[−1, 1]`) is below
//! [`HELD_ACTION_FLUCTUATION`] **and** its reward is below
//! [`COLLAPSED_REWARD_FRACTION`] of the best mean reward of its column.
//!
//! The second condition keeps a good policy that settles (reacher-easy at the
//! target moves as little) out of it. It applies where rewards are positive
//! (DMControl's lie in `[0, 1000]`); on tasks whose best mean is not positive
//! (the wave task's rewards are negative) no run is judged collapsed.
//!
//! Two causes hold an action, and the mark tells them apart where the result
//! records the actor's `tanh` head ([`head_saturated`]): `‡k` counts the
//! collapsed runs, `ˢj` the j of them whose head was saturated before the
//! best evaluation — the critic still pulls, but `tanh′` passes none of it on
//! to the weights (a flaw of the network and optimiser, which a bounded torso
//! prevents); the other k − j hold it with a live head, by the regulariser's
//! pull or the objective's.
use super::aggregate::Samples;
use crate::results::RunResult;

/// Fluctuation below which a policy is taken to hold one action.
pub const HELD_ACTION_FLUCTUATION: f64 = 5e-3;

/// A collapsed run's reward is below this fraction of its column's best mean.
pub const COLLAPSED_REWARD_FRACTION: f64 = 0.5;

/// A head is saturated when more than this fraction of its inputs lie beyond
/// `±SATURATED_PRE_TANH`.
pub const SATURATED_FRACTION: f64 = 0.5;

/// The legend's sentence for the mark.
pub const LEGEND: &str = "‡k: k of the cell's runs collapsed (the policy holds one action: action fluctuation below 0.005 per step, \
     with a reward below half its column's best mean); a cell with a collapsed run takes no part in smoothness rankings, \
     probabilities of improvement of smoothness or the claims audit's smoothness verdicts; ˢj: j of those k had a saturated tanh head \
     (over half of its inputs beyond ±5 in the updates before the best evaluation), a held action the critic's pull cannot undo";

/// Whether `r`'s actor head was saturated in the updates that made its best
/// policy: the learner point of the stretch that ends at the best evaluation
/// (the last one before it where that stretch has no actor step). `None`
/// where the result predates the diagnostic.
pub fn head_saturated(r: &RunResult) -> Option<bool> {
    let point = r.learner.iter().rev().filter(|p| p.step <= r.best.step).find(|p| p.pre_tanh_saturated.is_some())?;
    point.pre_tanh_saturated.map(|f| f > SATURATED_FRACTION)
}

/// How many of the runs [`collapsed_runs`] counts had a saturated head.
pub fn saturated_collapsed_runs(s: &Samples, best_mean_reward: f64) -> usize {
    (0..s.score.len()).filter(|&i| is_collapsed(s.score[i], s.fluctuation[i], best_mean_reward) && s.saturated.get(i).copied().flatten() == Some(true)).count()
}

/// Whether a run whose best evaluation scored `reward` with `fluctuation`
/// collapsed, given the best mean reward among the cells of its column: the
/// one rule the tables and the figures apply.
pub fn is_collapsed(reward: f64, fluctuation: f64, best_mean_reward: f64) -> bool {
    best_mean_reward > 0.0 && best_mean_reward.is_finite() && fluctuation < HELD_ACTION_FLUCTUATION && reward < COLLAPSED_REWARD_FRACTION * best_mean_reward
}

/// How many of the runs of `s` collapsed, given the best mean reward among
/// the cells of their column.
pub fn collapsed_runs(s: &Samples, best_mean_reward: f64) -> usize {
    s.score.iter().zip(&s.fluctuation).filter(|(r, f)| is_collapsed(**r, **f, best_mean_reward)).count()
}

/// The best mean reward among `cells` (none: `-∞`).
pub fn best_mean_reward<'a>(cells: impl IntoIterator<Item = &'a Samples>) -> f64 {
    cells.into_iter().filter(|s| !s.score.is_empty()).map(|s| s.score.iter().sum::<f64>() / s.score.len() as f64).fold(f64::NEG_INFINITY, f64::max)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cell(score: &[f64], fluctuation: &[f64]) -> Samples {
        Samples { seeds: (0..score.len() as u64).collect(), score: score.to_vec(), fluctuation: fluctuation.to_vec(), ..Default::default() }
    }

    #[test]
    fn a_held_action_with_a_low_reward_is_collapsed_and_a_settled_good_policy_is_not() {
        // walker-run, 100k steps: Vanilla moves; CAPS holds one action on the floor.
        let vanilla = cell(&[275.4, 372.3, 421.4], &[0.915, 1.082, 0.931]);
        let caps = cell(&[37.8, 37.7, 41.2], &[9.9e-6, 8.7e-4, 1.04e-3]);
        // The squared form's walker: low reward, but it moves.
        let squared = cell(&[42.3], &[0.047]);
        let best = best_mean_reward([&vanilla, &caps, &squared]);
        assert!((best - 356.366_666).abs() < 1e-3);
        assert_eq!(collapsed_runs(&caps, best), 3);
        assert_eq!(collapsed_runs(&vanilla, best), 0);
        assert_eq!(collapsed_runs(&squared, best), 0);
        // reacher-easy: still at the target (0.004) with a high reward is not a collapse.
        let reacher = cell(&[977.2, 786.8], &[0.0045, 0.0040]);
        assert_eq!(collapsed_runs(&reacher, 880.0), 0);
        // At the boundary: reward exactly half the best is not below it.
        assert_eq!(collapsed_runs(&cell(&[50.0], &[0.0]), 100.0), 0);
        assert_eq!(collapsed_runs(&cell(&[49.9], &[0.0]), 100.0), 1);
        // Negative rewards (the wave task): never judged.
        assert_eq!(collapsed_runs(&cell(&[-20.0], &[0.0]), -4.0), 0);
    }

    #[test]
    fn a_collapsed_run_with_a_saturated_head_is_told_from_one_held_by_its_pull() {
        // Three collapsed runs: one saturated, one with a live head, one without the diagnostic;
        // a fourth, saturated but earning its reward, is not collapsed at all.
        let mut s = cell(&[10.0, 12.0, 11.0, 800.0], &[0.0, 0.001, 0.0, 0.0]);
        s.saturated = vec![Some(true), Some(false), None, Some(true)];
        assert_eq!(collapsed_runs(&s, 800.0), 3);
        assert_eq!(saturated_collapsed_runs(&s, 800.0), 1);
    }
}
