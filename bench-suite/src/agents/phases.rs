//! Wall time per phase of an update, for the learner benchmark's breakdown.

/// Wall time per named phase of an update, for the learner benchmark's
/// breakdown. Off unless enabled; libtorch's CPU ops are synchronous, so a
/// lap measures the phase's own work.
#[derive(Debug, Default)]
pub struct PhaseTimer {
    enabled: bool,
    last: Option<std::time::Instant>,
    totals: Vec<(Phase, f64)>,
}

/// The phases of an update the learner benchmark times.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Phase {
    /// Sampling the replay.
    SampleBatch,
    /// The Bellman target, without gradient.
    BellmanTarget,
    /// The critic step, its target update included.
    CriticStep,
    /// The actor step, the regulariser included.
    ActorStep,
    /// SAC's temperature step.
    TemperatureStep,
    /// Reading the losses back.
    LossReadBack,
}

impl Phase {
    /// As the benchmark prints it.
    pub fn label(self) -> &'static str {
        match self {
            Phase::SampleBatch => "sample batch",
            Phase::BellmanTarget => "Bellman target (no grad)",
            Phase::CriticStep => "critic step (target update included)",
            Phase::ActorStep => "actor step (regulariser included)",
            Phase::TemperatureStep => "temperature step",
            Phase::LossReadBack => "loss read-back",
        }
    }
}

impl PhaseTimer {
    /// Starts recording.
    pub fn enable(&mut self) {
        self.enabled = true;
    }

    /// Marks the start of an update.
    pub fn start(&mut self) {
        if self.enabled {
            self.last = Some(std::time::Instant::now());
        }
    }

    /// Adds the time since the last mark to `phase`.
    pub fn lap(&mut self, phase: Phase) {
        let Some(last) = self.last else { return };
        let now = std::time::Instant::now();
        let dt = (now - last).as_secs_f64();
        match self.totals.iter_mut().find(|(p, _)| *p == phase) {
            Some((_, t)) => *t += dt,
            None => self.totals.push((phase, dt)),
        }
        self.last = Some(now);
    }

    /// Seconds per phase, in first-seen order.
    pub fn totals(&self) -> &[(Phase, f64)] {
        &self.totals
    }
}
