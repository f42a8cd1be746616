//! D4PG's actor threads act concurrently, yet a run is still a pure function
//! of its spec: transitions enter the replay in actor order at each sync.
use std::path::Path;

use bench_suite::config::Experiment;
use bench_suite::runner;

fn spec(actors: usize) -> bench_suite::config::RunSpec {
    let yaml = format!(
        "experiment: d4pg_actors\ndefaults:\n  steps: 900\n  learning_starts: 300\n  eval_every: 300\n  eval_episodes: 2\n  \
         d4pg: {{hidden: [16, 16], batch_size: 32, actors: {actors}, actor_sync_period: 40, prioritized: {{alpha: 0.6, beta: 0.4}}}}\n\
         groups:\n  main:\n    tasks: [wave_cosine]\n    algorithms: [d4pg]\n    regularisers: [grad_caps]\n    seeds: [3]\n"
    );
    Experiment::parse(Path::new("d4pg_actors.yaml"), &yaml).unwrap().expand(None).unwrap().remove(0)
}

#[test]
fn actor_threads_are_deterministic() {
    bench_suite::nn::use_one_compute_thread();
    let a = runner::train(&spec(3), &|_| {}).unwrap();
    let b = runner::train(&spec(3), &|_| {}).unwrap();
    assert_eq!(serde_json::to_string(&a).unwrap(), serde_json::to_string(&b).unwrap());
    // Every actor's episodes reach the replay: 900 steps / 200-step episodes,
    // split over three actors of 300 steps each → one finished episode each.
    assert_eq!(a.train_returns.len(), 3, "{:?}", a.train_returns);
    let single = runner::train(&spec(1), &|_| {}).unwrap();
    assert_ne!(serde_json::to_string(&a.curve).unwrap(), serde_json::to_string(&single.curve).unwrap());
}
