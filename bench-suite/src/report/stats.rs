//! The statistics every table uses.
//!
//! Over tasks, rliable's way (Agarwal et al. 2021, google-research/rliable
//! v1.2.0): a score matrix is `runs × tasks`; intervals are 95 % percentile
//! intervals of a stratified bootstrap that resamples each task's runs
//! independently (numpy's linear interpolation for the percentiles). The
//! bootstrap draws from a fixed PCG-64 stream, so a report is the same every
//! time it is made from the same results.
//!
//! Within one cell, by Student's t: at three seeds the percentile bootstrap
//! interval of a mean is the range of the seeds, which covers the true mean
//! far less often than 95 % (`tests::coverage_at_few_seeds`); the t interval
//! of a mean and Welch's interval of a difference of two means are what a
//! handful of seeds can honestly give.
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;

/// Bootstrap replicates of every interval (rliable's README uses 2,000 for
/// the probability of improvement).
pub const REPS: usize = 2000;
/// The bootstrap stream's seed.
const SEED: u64 = 0x5EED;

/// A point estimate with its 95 % interval.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Estimate {
    /// The statistic on the data.
    pub point: f64,
    /// 2.5th percentile of the bootstrap replicates.
    pub low: f64,
    /// 97.5th percentile.
    pub high: f64,
}

/// Arithmetic mean (NaN for no values).
pub fn mean(xs: &[f64]) -> f64 {
    xs.iter().sum::<f64>() / xs.len() as f64
}

/// Population standard deviation (ddof 0), the spread the tables print.
pub fn population_std(xs: &[f64]) -> f64 {
    let m = mean(xs);
    (xs.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / xs.len() as f64).sqrt()
}

/// scipy's `trim_mean(x, 0.25)` of all values: `⌊n/4⌋` cut from each end.
pub fn iqm(xs: &[f64]) -> f64 {
    let mut v = xs.to_vec();
    v.sort_by(f64::total_cmp);
    let k = v.len() / 4;
    mean(&v[k..v.len() - k])
}

/// The mean over tasks of the per-task means (`scores[task][run]`).
pub fn aggregate_mean(scores: &[Vec<f64>]) -> f64 {
    mean(&scores.iter().map(|t| mean(t)).collect::<Vec<_>>())
}

/// IQM over every run of every task.
pub fn aggregate_iqm(scores: &[Vec<f64>]) -> f64 {
    iqm(&scores.concat())
}

/// rliable's optimality gap at γ = 1: how far the normalised scores fall
/// short of 1, with scores above 1 counted as 1 — the mean over tasks of
/// the per-task mean of `max(0, 1 − x)` (rliable's `1 − mean(min(x, 1))`
/// over a rectangular matrix). Lower is better.
pub fn aggregate_optimality_gap(scores: &[Vec<f64>]) -> f64 {
    mean(&scores.iter().map(|t| mean(&t.iter().map(|x| (1.0 - x).max(0.0)).collect::<Vec<_>>())).collect::<Vec<_>>())
}

/// `P(X > Y)`: per task the mean over all pairs of `[x > y] + ½[x = y]`
/// (the Mann–Whitney `U/(n_x n_y)`), then the mean over tasks.
pub fn probability_of_improvement(x: &[Vec<f64>], y: &[Vec<f64>]) -> f64 {
    let per_task: Vec<f64> = x.iter().zip(y).map(|(xt, yt)| twice_u(xt, yt) as f64 / (2 * xt.len() * yt.len()) as f64).collect();
    mean(&per_task)
}

/// The level below which a permutation test's p-value tells two sides apart.
pub const SIGNIFICANCE: f64 = 0.05;

/// Random relabellings drawn where a task has too many to enumerate.
const PERMUTATIONS: usize = 20_000;
/// Seeds pooled in one task up to which every relabelling is enumerated (C(20, 10) = 184,756).
const MAX_ENUMERATED_SEEDS: usize = 20;

/// `2·U` of one task, the Mann–Whitney count of `x > y` pairs with ties as ½,
/// doubled so that it is an integer.
fn twice_u(x: &[f64], y: &[f64]) -> u64 {
    x.iter()
        .map(|a| {
            y.iter()
                .map(|b| {
                    if a > b {
                        2
                    } else if a == b {
                        1
                    } else {
                        0
                    }
                })
                .sum::<u64>()
        })
        .sum()
}

/// The two-sided p-value of the stratified permutation test of
/// [`probability_of_improvement`] against ½: under exchangeable seeds, every
/// relabelling of each task's pooled runs into `x`'s and `y`'s counts is as
/// likely as the one observed, and `p` is the share of relabellings whose P is
/// at least as far from ½. Exact (every relabelling of every task, the tasks'
/// distributions convolved) while each task pools at most 20 runs; otherwise
/// 20,000 relabellings drawn from the fixed stream. What it can show is
/// bounded by the seeds: three against three on one task give 20
/// relabellings, the observed one and its mirror among them, so `p` ≥ 0.1.
pub fn permutation_p(x: &[Vec<f64>], y: &[Vec<f64>]) -> f64 {
    // Each task's P as an integer on a common scale: 2U · L / (2 n m), L the lcm of the 2 n m.
    let sizes: Vec<u64> = x.iter().zip(y).map(|(a, b)| 2 * (a.len() * b.len()) as u64).collect();
    if sizes.contains(&0) {
        return 1.0;
    }
    let gcd = |mut a: u64, mut b: u64| {
        while b != 0 {
            (a, b) = (b, a % b);
        }
        a
    };
    let l = sizes.iter().fold(1, |l, &s| l / gcd(l, s) * s);
    let scaled = |t: usize, xs: &[f64], ys: &[f64]| twice_u(xs, ys) * (l / sizes[t]);
    let observed: u64 = x.iter().zip(y).enumerate().map(|(t, (a, b))| scaled(t, a, b)).sum();
    // |P − ½| on that scale, doubled: |2·S − T·L|.
    let centre = x.len() as u64 * l;
    let distance = |sum: u64| (2 * sum).abs_diff(centre);
    let far = distance(observed);
    if x.iter().zip(y).all(|(a, b)| a.len() + b.len() <= MAX_ENUMERATED_SEEDS) {
        // Per task, how many relabellings give each value; convolved over tasks.
        let mut counts: Vec<f64> = vec![1.0];
        for (t, (a, b)) in x.iter().zip(y).enumerate() {
            let pooled: Vec<f64> = a.iter().chain(b).copied().collect();
            // 2U = Σ over x's runs of twice its midrank in the pool, less nₓ(nₓ + 1).
            let twice_rank: Vec<u64> = pooled.iter().map(|v| pooled.iter().map(|w| twice_u(&[*v], &[*w])).sum::<u64>() + 1).collect();
            let offset = (a.len() * (a.len() + 1)) as u64;
            let mut task = vec![0.0; (l + 1) as usize];
            // Every nₓ-subset of the pool, in Gosper's order.
            let (n, k) = (pooled.len() as u32, a.len() as u32);
            let mut mask: u32 = (1 << k) - 1;
            while mask < 1 << n {
                let u = (0..n).filter(|i| mask >> i & 1 == 1).map(|i| twice_rank[i as usize]).sum::<u64>() - offset;
                task[(u * (l / sizes[t])) as usize] += 1.0;
                let low = mask & mask.wrapping_neg();
                let ripple = mask + low;
                mask = (((ripple ^ mask) >> 2) / low) | ripple;
            }
            let mut next = vec![0.0; counts.len() + task.len() - 1];
            for (i, c) in counts.iter().enumerate().filter(|(_, c)| **c > 0.0) {
                for (j, d) in task.iter().enumerate().filter(|(_, d)| **d > 0.0) {
                    next[i + j] += c * d;
                }
            }
            counts = next;
        }
        let total: f64 = counts.iter().sum();
        let as_far: f64 = counts.iter().enumerate().filter(|(sum, _)| distance(*sum as u64) >= far).map(|(_, c)| c).sum();
        return as_far / total;
    }
    let mut rng = Pcg64::seed_from_u64(SEED);
    let mut as_far = 0;
    for _ in 0..PERMUTATIONS {
        let mut sum = 0;
        for (t, (a, b)) in x.iter().zip(y).enumerate() {
            let mut pooled: Vec<f64> = a.iter().chain(b).copied().collect();
            // A uniform relabelling: the first `a.len()` of a Fisher–Yates shuffle are `x`'s.
            for i in (1..pooled.len()).rev() {
                pooled.swap(i, rng.random_range(0..=i));
            }
            let (xs, ys) = pooled.split_at(a.len());
            sum += scaled(t, xs, ys);
        }
        as_far += usize::from(distance(sum) >= far);
    }
    // The observed labelling counts as one of the relabellings.
    (as_far + 1) as f64 / (PERMUTATIONS + 1) as f64
}

/// numpy's `percentile(v, q)` with linear interpolation.
pub fn percentile(v: &[f64], q: f64) -> f64 {
    let mut s = v.to_vec();
    s.sort_by(f64::total_cmp);
    let pos = q / 100.0 * (s.len() - 1) as f64;
    let (lo, frac) = (pos.floor() as usize, pos - pos.floor());
    if lo + 1 < s.len() { s[lo] + frac * (s[lo + 1] - s[lo]) } else { s[lo] }
}

/// Resamples each task's runs with replacement (one draw per cell).
fn resample(scores: &[Vec<f64>], rng: &mut Pcg64) -> Vec<Vec<f64>> {
    scores.iter().map(|t| (0..t.len()).map(|_| t[rng.random_range(0..t.len())]).collect()).collect()
}

fn interval(point: f64, mut replicate: impl FnMut(&mut Pcg64) -> f64) -> Estimate {
    let mut rng = Pcg64::seed_from_u64(SEED);
    let reps: Vec<f64> = (0..REPS).map(|_| replicate(&mut rng)).collect();
    Estimate { point, low: percentile(&reps, 2.5), high: percentile(&reps, 97.5) }
}

/// `statistic` of one score matrix with its stratified-bootstrap interval.
pub fn estimate(scores: &[Vec<f64>], statistic: fn(&[Vec<f64>]) -> f64) -> Estimate {
    estimate_by(scores, &statistic)
}

/// [`estimate`] for a statistic that carries parameters (e.g. a profile's τ).
pub fn estimate_by(scores: &[Vec<f64>], statistic: &dyn Fn(&[Vec<f64>]) -> f64) -> Estimate {
    interval(statistic(scores), |rng| statistic(&resample(scores, rng)))
}

/// The median over tasks of the per-task means (numpy's median: the mean of
/// the middle two for an even count).
pub fn aggregate_median(scores: &[Vec<f64>]) -> f64 {
    let mut means: Vec<f64> = scores.iter().map(|t| mean(t)).collect();
    means.sort_by(f64::total_cmp);
    let n = means.len();
    if n % 2 == 1 { means[n / 2] } else { (means[n / 2 - 1] + means[n / 2]) / 2.0 }
}

/// A score-distribution performance profile at `tau`: the fraction of all
/// runs of all tasks that score strictly above it.
pub fn performance_profile(scores: &[Vec<f64>], tau: f64) -> f64 {
    let all = scores.concat();
    all.iter().filter(|&&x| x > tau).count() as f64 / all.len() as f64
}

/// Score matrices in rliable's layout (`runs × tasks`) and what to estimate
/// on them: the input of `bench-suite stats`.
#[derive(Debug, Clone, serde::Deserialize)]
pub struct StatsInput {
    /// Named score matrices, `[run][task]`.
    pub scores: std::collections::BTreeMap<String, Vec<Vec<f64>>>,
    /// Pairs `(x, y)` whose probability of improvement `P(x > y)` to estimate.
    #[serde(default)]
    pub comparisons: Vec<(String, String)>,
    /// Thresholds of the performance profiles.
    #[serde(default)]
    pub taus: Vec<f64>,
}

/// `[point, low, high]` of each estimate.
#[derive(Debug, Clone, serde::Serialize)]
pub struct StatsOutput {
    /// Per matrix: `mean`, `median`, `iqm`, `optimality_gap`.
    pub aggregates: std::collections::BTreeMap<String, std::collections::BTreeMap<&'static str, [f64; 3]>>,
    /// Per comparison `x>y`.
    pub probability_of_improvement: std::collections::BTreeMap<String, [f64; 3]>,
    /// Per matrix, one estimate per τ.
    pub performance_profiles: std::collections::BTreeMap<String, Vec<[f64; 3]>>,
}

/// Every estimate `input` asks for, with [`REPS`] replicates each.
pub fn estimates(input: &StatsInput) -> anyhow::Result<StatsOutput> {
    let task_major = |name: &str| -> anyhow::Result<Vec<Vec<f64>>> {
        let m = input.scores.get(name).ok_or_else(|| anyhow::anyhow!("no score matrix named `{name}`"))?;
        let tasks = m.first().map_or(0, Vec::len);
        anyhow::ensure!(tasks > 0 && m.iter().all(|r| r.len() == tasks), "`{name}` must be a non-empty runs × tasks matrix with equal rows");
        anyhow::ensure!(m.iter().flatten().all(|x| x.is_finite()), "`{name}` has a non-finite score");
        Ok((0..tasks).map(|t| m.iter().map(|r| r[t]).collect()).collect())
    };
    let triple = |e: Estimate| [e.point, e.low, e.high];
    let mut out = StatsOutput { aggregates: Default::default(), probability_of_improvement: Default::default(), performance_profiles: Default::default() };
    for name in input.scores.keys() {
        let s = task_major(name)?;
        let aggs = [
            ("mean", aggregate_mean as fn(&[Vec<f64>]) -> f64),
            ("median", aggregate_median),
            ("iqm", aggregate_iqm),
            ("optimality_gap", aggregate_optimality_gap),
        ];
        out.aggregates.insert(name.clone(), aggs.into_iter().map(|(k, f)| (k, triple(estimate(&s, f)))).collect());
        if !input.taus.is_empty() {
            out.performance_profiles.insert(name.clone(), input.taus.iter().map(|&tau| triple(estimate_by(&s, &|m| performance_profile(m, tau)))).collect());
        }
    }
    for (x, y) in &input.comparisons {
        let (sx, sy) = (task_major(x)?, task_major(y)?);
        anyhow::ensure!(sx.len() == sy.len(), "`{x}` and `{y}` have different task counts");
        out.probability_of_improvement.insert(format!("{x}>{y}"), triple(paired_estimate(&sx, &sy, probability_of_improvement)));
    }
    Ok(out)
}

/// The sample variance (`n − 1` in the denominator).
fn sample_variance(xs: &[f64]) -> f64 {
    let m = mean(xs);
    xs.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (xs.len() as f64 - 1.0)
}

/// The 97.5th percentile of Student's t with `df` degrees of freedom.
fn t_975(df: f64) -> f64 {
    use statrs::distribution::{ContinuousCDF, StudentsT};
    StudentsT::new(0.0, 1.0, df).map_or(f64::NAN, |t| t.inverse_cdf(0.975))
}

/// The mean of one cell's seeds with its 95 % Student-t interval,
/// `x̄ ± t₀.₉₇₅(n − 1)·s/√n` (one seed: the value, no width).
pub fn mean_estimate(xs: &[f64]) -> Estimate {
    let (n, m) = (xs.len(), mean(xs));
    if n < 2 {
        return Estimate { point: m, low: m, high: m };
    }
    let half = t_975(n as f64 - 1.0) * (sample_variance(xs) / n as f64).sqrt();
    Estimate { point: m, low: m - half, high: m + half }
}

/// The mean of one cell's seeds with its percentile-bootstrap interval (the
/// range of the seeds at n = 3; for comparison in the coverage test).
pub fn mean_bootstrap_estimate(xs: &[f64]) -> Estimate {
    estimate(&[xs.to_vec()], aggregate_mean)
}

/// A statistic of two score matrices (runs × tasks each), e.g. [`probability_of_improvement`].
pub type PairedStatistic = fn(&[Vec<f64>], &[Vec<f64>]) -> f64;

/// `statistic(x, y)` of two score matrices, each resampled independently.
pub fn paired_estimate(x: &[Vec<f64>], y: &[Vec<f64>], statistic: PairedStatistic) -> Estimate {
    interval(statistic(x, y), |rng| {
        let (rx, ry) = (resample(x, rng), resample(y, rng));
        statistic(&rx, &ry)
    })
}

/// `mean(x) − mean(y)` of two cells with Welch's 95 % interval:
/// `d ± t₀.₉₇₅(ν)·√(s²ₓ/n + s²ᵧ/m)`, `ν` by Welch–Satterthwaite. Each side
/// needs two seeds; two cells without spread have an interval of no width.
pub fn difference_of_means(x: &[f64], y: &[f64]) -> Estimate {
    let d = mean(x) - mean(y);
    if x.len() < 2 || y.len() < 2 {
        return Estimate { point: d, low: f64::NEG_INFINITY, high: f64::INFINITY };
    }
    let (vx, vy) = (sample_variance(x) / x.len() as f64, sample_variance(y) / y.len() as f64);
    let se2 = vx + vy;
    if se2 == 0.0 {
        return Estimate { point: d, low: d, high: d };
    }
    let df = se2 * se2 / (vx * vx / (x.len() as f64 - 1.0) + vy * vy / (y.len() as f64 - 1.0));
    let half = t_975(df) * se2.sqrt();
    Estimate { point: d, low: d - half, high: d + half }
}

/// How one cell of a column compares with the others.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Rank {
    /// The best mean, and the interval of its difference to the runner-up excludes 0.
    Best,
    /// The best mean, or within the interval of it: not told apart from the best.
    Tied,
    /// Neither.
    Other,
}

/// The fewest seeds a cell needs on each side before two cells are told
/// apart, and before a probability of improvement is given: with two, a
/// sample variance has one degree of freedom and is no estimate of a seed's
/// spread, and two seeds against two that merely do not overlap happen one
/// time in three by chance (2/C(4, 2)).
pub const MIN_SEEDS_TO_SEPARATE: usize = 3;

/// Ranks the cells of a column (`None`: no data, or left out of the
/// ranking). Only cells with [`MIN_SEEDS_TO_SEPARATE`] seeds or more take
/// part; the others are `Other`. The best mean among them is `Best` where the
/// bootstrap interval of its difference to every other one excludes 0;
/// otherwise it and every cell not told apart from it are `Tied`. A cell alone
/// in the ranking is `Other`: it has nothing to be told apart from.
pub fn rank_column(cells: &[Option<&[f64]>], higher_is_better: bool) -> Vec<Rank> {
    let sign = if higher_is_better { 1.0 } else { -1.0 };
    let present: Vec<(usize, &[f64])> = cells.iter().enumerate().filter_map(|(i, c)| c.filter(|c| c.len() >= MIN_SEEDS_TO_SEPARATE).map(|c| (i, c))).collect();
    let mut ranks = vec![Rank::Other; cells.len()];
    if present.len() < 2 {
        return ranks;
    }
    let Some(&(best, best_xs)) = present.iter().max_by(|a, b| (sign * mean(a.1)).total_cmp(&(sign * mean(b.1)))) else { return ranks };
    let mut tied = Vec::new();
    for &(i, xs) in &present {
        if i == best {
            continue;
        }
        let d = difference_of_means(best_xs, xs);
        let separated = if higher_is_better { d.low > 0.0 } else { d.high < 0.0 };
        if !separated {
            tied.push(i);
        }
    }
    ranks[best] = if tied.is_empty() { Rank::Best } else { Rank::Tied };
    for i in tied {
        ranks[i] = Rank::Tied;
    }
    ranks
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand_distr::{Distribution, Exp, Normal};

    /// How often the 95 % interval of `interval` covers the true mean of
    /// `draw`, over `samples` samples of `n`.
    fn coverage(n: usize, samples: usize, true_mean: f64, draw: &dyn Fn(&mut Pcg64) -> f64, interval: fn(&[f64]) -> Estimate) -> f64 {
        let mut rng = Pcg64::seed_from_u64(n as u64);
        let hits = (0..samples)
            .filter(|_| {
                let xs: Vec<f64> = (0..n).map(|_| draw(&mut rng)).collect();
                let e = interval(&xs);
                e.low <= true_mean && true_mean <= e.high
            })
            .count();
        hits as f64 / samples as f64
    }

    #[test]
    fn coverage_at_few_seeds() {
        let normal = Normal::new(10.0, 3.0).unwrap();
        let exponential = Exp::new(1.0).unwrap();
        for n in [3, 5, 10] {
            // Normal seeds: the t interval covers 95 % within 2 points.
            let t = coverage(n, 10_000, 10.0, &|r| normal.sample(r), mean_estimate);
            assert!((t - 0.95).abs() <= 0.02, "t interval, normal, n = {n}: {t}");
            // Skewed seeds (exponential): t undercovers at few seeds (88–90 % here).
            let t_skewed = coverage(n, 10_000, 1.0, &|r| exponential.sample(r), mean_estimate);
            eprintln!("t interval at n = {n}: normal {t}, exponential {t_skewed}");
            assert!(t_skewed >= 0.87, "exponential, n = {n}: t {t_skewed}");
        }
        // The percentile bootstrap at three seeds (the seeds' range) covers far less, on both.
        let boot = coverage(3, 1000, 10.0, &|r| normal.sample(r), mean_bootstrap_estimate);
        let boot_skewed = coverage(3, 1000, 1.0, &|r| exponential.sample(r), mean_bootstrap_estimate);
        eprintln!("percentile bootstrap at n = 3: normal {boot}, exponential {boot_skewed}");
        assert!(boot < 0.80 && boot_skewed < 0.80, "bootstrap at n = 3: normal {boot}, exponential {boot_skewed}");
        // Welch: two normal cells of unequal spread, the same mean: 0 lies in 95 % of the intervals.
        let (a, b) = (Normal::new(5.0, 1.0).unwrap(), Normal::new(5.0, 4.0).unwrap());
        let mut rng = Pcg64::seed_from_u64(9);
        let covered = (0..10_000)
            .filter(|_| {
                let x: Vec<f64> = (0..3).map(|_| a.sample(&mut rng)).collect();
                let y: Vec<f64> = (0..3).map(|_| b.sample(&mut rng)).collect();
                let d = difference_of_means(&x, &y);
                d.low <= 0.0 && 0.0 <= d.high
            })
            .count() as f64
            / 10_000.0;
        assert!((covered - 0.95).abs() <= 0.02, "Welch, 3 against 3: {covered}");
    }

    #[test]
    fn t_and_welch_intervals_by_hand() {
        // 1, 2, 3: mean 2, s = 1, t₀.₉₇₅(2) = 4.302653: 2 ± 4.302653/√3.
        let e = mean_estimate(&[1.0, 2.0, 3.0]);
        assert!((e.high - 2.0 - 4.302_653 / 3f64.sqrt()).abs() < 1e-5, "{e:?}");
        // Equal variances and sizes: Welch's ν = 2(n − 1) = 4, t₀.₉₇₅(4) = 2.776445, se = √(2/3).
        let d = difference_of_means(&[4.0, 5.0, 6.0], &[1.0, 2.0, 3.0]);
        assert!((d.point - 3.0).abs() < 1e-12 && (d.low - (3.0 - 2.776_445 * (2.0f64 / 3.0).sqrt())).abs() < 1e-5, "{d:?}");
        assert_eq!(mean_estimate(&[7.0]), Estimate { point: 7.0, low: 7.0, high: 7.0 });
    }

    /// rliable's `metrics_test.py` arrays, as `[task][run]`.
    fn x() -> Vec<Vec<f64>> {
        vec![vec![1.0, 2.0, 1.0, 2.0], vec![2.0, 2.0, 1.0, 1.0]]
    }
    fn y() -> Vec<Vec<f64>> {
        vec![vec![1.0, 2.0, 3.0], vec![1.0, 2.0, 3.0]]
    }

    #[test]
    fn rliable_test_vectors() {
        assert_eq!(aggregate_mean(&x()), 1.5);
        assert_eq!(aggregate_iqm(&x()), 1.5);
        assert_eq!(aggregate_mean(&y()), 2.0);
        assert_eq!(aggregate_iqm(&y()), 2.0);
        assert!((probability_of_improvement(&x(), &y()) - 1.0 / 3.0).abs() < 1e-15);
        // Identical columns: ½.
        assert_eq!(probability_of_improvement(&y(), &y()), 0.5);
        assert_eq!((aggregate_median(&x()), aggregate_median(&y())), (1.5, 2.0));
    }

    #[test]
    fn optimality_gap_by_hand() {
        // Task one: shortfalls 0.5 and 0 (1.2 counts as 1); task two: 0.1. Mean over tasks (0.25 + 0.1) / 2.
        let s = vec![vec![0.5, 1.2], vec![0.9]];
        assert!((aggregate_optimality_gap(&s) - 0.175).abs() < 1e-15);
        assert_eq!(aggregate_optimality_gap(&[vec![1.0, 3.0]]), 0.0);
    }

    #[test]
    fn median_and_profile_by_hand() {
        // Task means 1, 4, 2: median 2; with a fourth task of mean 3, (2 + 3) / 2.
        let s = vec![vec![1.0, 1.0], vec![3.0, 5.0], vec![2.0, 2.0]];
        assert_eq!(aggregate_median(&s), 2.0);
        let mut four = s.clone();
        four.push(vec![3.0, 3.0]);
        assert_eq!(aggregate_median(&four), 2.5);
        // 8 scores; strictly above 2: 3, 5, 3, 3.
        assert_eq!(performance_profile(&four, 2.0), 0.5);
        assert_eq!(performance_profile(&four, 5.0), 0.0);
        assert_eq!(performance_profile(&four, 0.0), 1.0);
    }

    #[test]
    fn the_stats_input_is_read_in_rliable_s_layout() {
        // rliable's x (runs × tasks) and y: the same numbers as the test vectors above.
        let input: StatsInput =
            serde_json::from_str(r#"{"scores": {"x": [[1,2],[2,2],[1,1],[2,1]], "y": [[1,1],[2,2],[3,3]]}, "comparisons": [["x","y"]], "taus": [1.5]}"#)
                .unwrap();
        let out = estimates(&input).unwrap();
        assert_eq!(out.aggregates["x"]["mean"][0], 1.5);
        assert_eq!(out.aggregates["y"]["iqm"][0], 2.0);
        assert!((out.probability_of_improvement["x>y"][0] - 1.0 / 3.0).abs() < 1e-15);
        assert_eq!(out.performance_profiles["x"][0][0], 0.5);
        let [p, lo, hi] = out.aggregates["x"]["mean"];
        assert!(lo < p && p < hi, "{lo} < {p} < {hi}");
        let ragged: StatsInput = serde_json::from_str(r#"{"scores": {"x": [[1,2],[3]]}}"#).unwrap();
        assert!(estimates(&ragged).unwrap_err().to_string().contains("equal rows"));
    }

    #[test]
    fn iqm_cuts_a_quarter_from_each_end_by_floor() {
        // n = 10: k = 2 cut from each end → mean of 3..=8.
        let v: Vec<f64> = (1..=10).map(f64::from).collect();
        assert_eq!(iqm(&v), 5.5);
        assert_eq!(iqm(&[1.0, 2.0, 3.0, 100.0, 4.0, 5.0, 6.0, 7.0]), 4.5);
    }

    #[test]
    fn percentile_interpolates_linearly_as_numpy() {
        let v = [1.0, 2.0, 3.0, 4.0];
        assert_eq!(percentile(&v, 50.0), 2.5);
        assert!((percentile(&v, 2.5) - 1.075).abs() < 1e-12);
        assert!((percentile(&v, 97.5) - 3.925).abs() < 1e-12);
    }

    #[test]
    fn intervals_bracket_the_point_and_collapse_on_constants() {
        let e = mean_estimate(&[1.0, 2.0, 3.0, 4.0, 10.0]);
        assert!(e.low < e.point && e.point < e.high, "{e:?}");
        assert_eq!(mean_estimate(&[2.0; 5]), Estimate { point: 2.0, low: 2.0, high: 2.0 });
        let p = paired_estimate(&x(), &y(), probability_of_improvement);
        assert!(p.low < p.point && p.point < p.high, "{p:?}");
        // Deterministic: the same interval every time.
        assert_eq!(p, paired_estimate(&x(), &y(), probability_of_improvement));
    }

    #[test]
    fn permutation_p_by_hand() {
        // One task, three against three, separated: 20 relabellings, P = 1 and P = 0 as far from ½.
        assert!((permutation_p(&[vec![3.0, 4.0, 5.0]], &[vec![0.0, 1.0, 2.0]]) - 0.1).abs() < 1e-12);
        // Two against two: 6 relabellings.
        assert!((permutation_p(&[vec![3.0, 4.0]], &[vec![0.0, 1.0]]) - 1.0 / 3.0).abs() < 1e-12);
        // All ties: P = ½ exactly, every relabelling as far.
        assert_eq!(permutation_p(&[vec![1.0; 3]], &[vec![1.0; 3]]), 1.0);
        // x = (2, 3), y = (1, 3): U = 1 + ½ + 1 + 0 = 2.5 of 4, P = 0.625; pooled 1, 2, 3, 3, the six
        // relabellings' U: {1,2} 0, {1,3} 1.5, {1,3'} 1.5, {2,3} 2.5, {2,3'} 2.5, {3,3'} 4 → |P − ½| ≥ 0.125 for all six.
        assert_eq!(permutation_p(&[vec![2.0, 3.0]], &[vec![1.0, 3.0]]), 1.0);
        // Four tasks, each separated three against three: only the all-up and all-down labellings.
        let (up, down) = (vec![vec![3.0, 4.0, 5.0]; 4], vec![vec![0.0, 1.0, 2.0]; 4]);
        assert!((permutation_p(&up, &down) - 2.0 / 20f64.powi(4)).abs() < 1e-15);
        // Tasks of different sizes share one scale: three against three beside two against two.
        let mixed = permutation_p(&[vec![3.0, 4.0, 5.0], vec![3.0, 4.0]], &[vec![0.0, 1.0, 2.0], vec![0.0, 1.0]]);
        assert!((mixed - 2.0 / 120.0).abs() < 1e-12, "{mixed}");
        // Beyond 20 pooled runs, drawn relabellings: eleven against eleven, separated (exact p = 2/C(22, 11) ≈ 3e-6).
        let (hi, lo): (Vec<f64>, Vec<f64>) = ((11..22).map(f64::from).collect(), (0..11).map(f64::from).collect());
        let p = permutation_p(std::slice::from_ref(&hi), std::slice::from_ref(&lo));
        assert!(p < 1e-3 && p > 0.0, "{p}");
        assert_eq!(p, permutation_p(&[hi], &[lo]), "the draw is the fixed stream's");
    }

    #[test]
    fn under_exchangeable_seeds_the_permutation_test_errs_at_its_level_and_the_bootstrap_rule_more() {
        // Three seeds a side from one distribution: how often each rule calls a winner, on one task
        // and on four. The bootstrap interval excludes ½ whenever one task's seeds do not overlap
        // (1 time in 10 by chance); the permutation test cannot reach 0.05 there.
        let normal = Normal::new(0.0, 1.0).unwrap();
        let mut rng = Pcg64::seed_from_u64(7);
        let trials = 400;
        for tasks in [1, 4] {
            let (mut permutation, mut bootstrap) = (0, 0);
            for _ in 0..trials {
                let mut draw = || (0..tasks).map(|_| (0..3).map(|_| normal.sample(&mut rng)).collect::<Vec<f64>>()).collect::<Vec<_>>();
                let (x, y) = (draw(), draw());
                permutation += usize::from(permutation_p(&x, &y) < SIGNIFICANCE);
                let e = paired_estimate(&x, &y, probability_of_improvement);
                bootstrap += usize::from(e.low > 0.5 || e.high < 0.5);
            }
            let (permutation, bootstrap) = (permutation as f64 / trials as f64, bootstrap as f64 / trials as f64);
            eprintln!("false calls at 3 seeds × {tasks} tasks: permutation {permutation}, bootstrap interval {bootstrap}");
            assert!(permutation <= SIGNIFICANCE + 0.03, "{tasks} tasks: {permutation}");
            assert!(bootstrap > permutation, "{tasks} tasks: {bootstrap} against {permutation}");
            if tasks == 1 {
                assert_eq!(permutation, 0.0);
                assert!(bootstrap > 0.07, "{bootstrap}");
            }
        }
    }

    #[test]
    fn bold_only_where_the_interval_separates() {
        let a: &[f64] = &[10.0, 10.5, 11.0, 10.2, 10.8];
        let b: &[f64] = &[5.0, 5.5, 6.0, 5.2, 5.8];
        let c: &[f64] = &[10.1, 10.4, 10.9, 10.3, 10.6];
        assert_eq!(rank_column(&[Some(a), Some(b)], true), vec![Rank::Best, Rank::Other]);
        assert_eq!(rank_column(&[Some(a), Some(b)], false), vec![Rank::Other, Rank::Best]);
        assert_eq!(rank_column(&[Some(a), Some(b), Some(c)], true), vec![Rank::Tied, Rank::Other, Rank::Tied]);
        assert_eq!(rank_column(&[None, Some(b)], true), vec![Rank::Other, Rank::Other]);
        // One seed per cell: no interval, so no cell takes part.
        assert_eq!(rank_column(&[Some(&[1.0][..]), Some(&[0.0][..])], true), vec![Rank::Other, Rank::Other]);
        // Two seeds each, not overlapping: every resample separates them, yet under
        // exchangeable seeds that happens a third of the time; three seeds each may be told apart.
        let (two_hi, two_lo): (&[f64], &[f64]) = (&[9.0, 10.0], &[1.0, 2.0]);
        assert!(difference_of_means(two_hi, two_lo).low > 0.0);
        assert_eq!(rank_column(&[Some(two_hi), Some(two_lo)], true), vec![Rank::Other, Rank::Other]);
        let (three_hi, three_lo): (&[f64], &[f64]) = (&[9.0, 10.0, 9.5], &[1.0, 2.0, 1.5]);
        assert_eq!(rank_column(&[Some(three_hi), Some(three_lo)], true), vec![Rank::Best, Rank::Other]);
        // A one-seed cell with the highest mean is neither best nor tied, and does not
        // stop the three-seed cells from being told apart.
        assert_eq!(rank_column(&[Some(&[99.0][..]), Some(three_hi), Some(three_lo)], true), vec![Rank::Other, Rank::Best, Rank::Other]);
    }
}
