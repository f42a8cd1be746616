//! A setting's own rule. Each algorithm's and regulariser's config checks
//! its settings in its own file and says which key broke which rule;
//! `config` then locates the failure at that key's line in the experiment file.

/// A setting broke its rule: the key within its section (`actor_lr` of
/// `sac:`) and what is wrong with its value.
#[derive(Debug, Clone, PartialEq)]
pub struct SettingError {
    /// The key within its section.
    pub key: &'static str,
    /// What is wrong, and what the value must be.
    pub message: String,
}

/// `Ok` if `holds`, else the error at `key` that `message` says.
pub fn require(holds: bool, key: &'static str, message: impl FnOnce() -> String) -> Result<(), SettingError> {
    if holds { Ok(()) } else { Err(SettingError { key, message: message() }) }
}

/// An optimiser's step size: positive and finite.
pub fn learning_rate(key: &'static str, lr: f64) -> Result<(), SettingError> {
    require(lr.is_finite() && lr > 0.0, key, || format!("`{key}` is {lr}: a learning rate must be positive and finite"))
}

/// The discount `γ`, in (0, 1].
pub fn discount(gamma: f64) -> Result<(), SettingError> {
    require(gamma > 0.0 && gamma <= 1.0, "gamma", || format!("`gamma` is {gamma}: it must be in (0, 1]"))
}

/// The target networks' smoothing coefficient `τ`, in (0, 1].
pub fn soft_update(tau: f64) -> Result<(), SettingError> {
    require(tau > 0.0 && tau <= 1.0, "tau", || format!("`tau` is {tau}: it must be in (0, 1]"))
}

/// A quantity that is finite and at least 0 (`what` names it in the message).
pub fn non_negative(key: &'static str, what: &str, x: f64) -> Result<(), SettingError> {
    require(x.is_finite() && x >= 0.0, key, || format!("{what} is {x}: it must be finite and at least 0"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_rule_holds_at_its_bounds_and_fails_past_them() {
        assert!(learning_rate("actor_lr", 1e-30).is_ok());
        for lr in [0.0, -1e-4, f64::INFINITY, f64::NAN] {
            assert_eq!(learning_rate("actor_lr", lr).unwrap_err().key, "actor_lr");
        }
        assert!(discount(1.0).is_ok() && discount(0.0).is_err() && discount(1.0 + 1e-12).is_err());
        assert!(soft_update(1.0).is_ok() && soft_update(0.0).is_err());
        assert!(non_negative("sigma", "σ", 0.0).is_ok());
        assert_eq!(non_negative("sigma", "σ", -0.5).unwrap_err().message, "σ is -0.5: it must be finite and at least 0");
    }
}
