//! The names the paper prints for the suite's tasks and regularisers.

/// Short names of regularisers (YAML name to the paper's label).
pub fn short_label(reg: &str) -> &str {
    match reg {
        "vanilla" => "Vanilla",
        "caps" => "CAPS",
        "grad_caps" => "Grad-CAPS",
        other => other,
    }
}

/// Human names of tasks as the paper's tables print them.
pub fn task_label(task: &str) -> String {
    match task {
        "wave_square" => "Square Wave".into(),
        "wave_cosine" => "Cosine Wave".into(),
        "reacher_easy" => "Reacher".into(),
        "cartpole_swingup" => "Cartpole".into(),
        "walker_run" => "Walker".into(),
        "ball_in_cup_catch" => "Ball-In-Cup".into(),
        "half_cheetah" => "Half-Cheetah".into(),
        "humanoid" => "Humanoid".into(),
        "car_racing" => "Car Racing".into(),
        other => other.to_owned(),
    }
}
