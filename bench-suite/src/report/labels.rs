//! The paper's names for tasks and regularisers named by text (the paper's
//! values and the claims file); the enums' `paper_label` methods name them
//! where the type is known.
use envs::TaskId;

use crate::regularisers::RegulariserKind;

/// The paper's label of the regulariser named `reg` (the name itself if none is).
pub fn short_label(reg: &str) -> &str {
    RegulariserKind::ALL.iter().find(|r| r.name() == reg).map_or(reg, |r| r.paper_label())
}

/// The paper's label of the task named `task` (the name itself if none is).
pub fn task_label(task: &str) -> String {
    TaskId::ALL.into_iter().find(|t| t.name() == task).map_or(task, |t| t.paper_label()).to_owned()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_become_the_papers_labels_and_unknown_names_stay() {
        assert_eq!(task_label("walker_run"), "Walker");
        assert_eq!(task_label("ball_in_cup_catch"), "Ball-In-Cup");
        assert_eq!(short_label("grad_caps"), "Grad-CAPS");
        assert_eq!(task_label("some_task"), "some_task");
        assert_eq!(short_label("l2"), "l2");
    }
}
