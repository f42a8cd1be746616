//! A setting's own rule. A value whose rule is its type's ([`LearningRate`],
//! [`UnitInterval`], [`Distinct`]) is checked as the YAML reader reads it, so the
//! error is located at the value itself, whichever section supplied it. Rules
//! that relate settings are each config's `check`, in its own file, which says
//! which key broke which rule; `config` then locates that key's line.
use serde::{Deserialize, Serialize};

/// A bounded `f64` setting: read through `TryFrom<f64>`, which refuses a value
/// outside the bounds, and written as the plain number.
macro_rules! bounded_f64 {
    ($(#[doc = $doc:literal])+ $name:ident, $what:literal, $rule:literal, |$v:ident| $holds:expr) => {
        $(#[doc = $doc])+
        #[derive(Debug, Clone, Copy, PartialEq, PartialOrd, Serialize, Deserialize)]
        #[serde(try_from = "f64", into = "f64")]
        pub struct $name(f64);

        impl $name {
            /// A constant of the code's (a default): `v` must keep the rule, or this panics.
            pub const fn new(v: f64) -> Self {
                let $v = v;
                assert!($holds, concat!($what, " must be ", $rule));
                Self(v)
            }

            /// The value.
            pub const fn get(self) -> f64 {
                self.0
            }
        }

        impl TryFrom<f64> for $name {
            type Error = String;
            fn try_from($v: f64) -> Result<Self, String> {
                if $holds { Ok(Self($v)) } else { Err(format!(concat!("{} is not ", $what, ": it must be ", $rule), $v)) }
            }
        }

        impl From<$name> for f64 {
            fn from(x: $name) -> f64 {
                x.0
            }
        }
    };
}

bounded_f64!(
    /// An optimiser's step size: positive and finite.
    LearningRate, "a learning rate", "positive and finite", |v| v.is_finite() && v > 0.0
);
bounded_f64!(
    /// A coefficient in (0, 1]: the discount `γ`, the target networks' smoothing `τ`.
    UnitInterval, "in (0, 1]", "greater than 0 and at most 1", |v| v > 0.0 && v <= 1.0
);

/// A list without duplicates (seeds, λ_T values): a value listed twice would
/// make two runs with one id. Read through `TryFrom<Vec<T>>`, written as the list.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(
    try_from = "Vec<T>",
    into = "Vec<T>",
    bound(deserialize = "T: Deserialize<'de> + PartialEq + std::fmt::Display + Clone", serialize = "T: Serialize + Clone")
)]
pub struct Distinct<T>(Vec<T>);

impl<T: PartialEq + std::fmt::Display> TryFrom<Vec<T>> for Distinct<T> {
    type Error = String;
    fn try_from(v: Vec<T>) -> Result<Self, String> {
        match v.iter().enumerate().find(|(i, x)| v[..*i].contains(x)) {
            Some((_, x)) => Err(format!("{x} is listed twice: two runs would share one id")),
            None => Ok(Self(v)),
        }
    }
}

impl<T> From<Distinct<T>> for Vec<T> {
    fn from(d: Distinct<T>) -> Vec<T> {
        d.0
    }
}

impl<'a, T> IntoIterator for &'a Distinct<T> {
    type Item = &'a T;
    type IntoIter = std::slice::Iter<'a, T>;
    fn into_iter(self) -> Self::IntoIter {
        self.0.iter()
    }
}

impl<T> std::ops::Deref for Distinct<T> {
    type Target = [T];
    fn deref(&self) -> &[T] {
        &self.0
    }
}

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

/// A quantity that is finite and at least 0 (`what` names it in the message).
pub fn non_negative(key: &'static str, what: &str, x: f64) -> Result<(), SettingError> {
    require(x.is_finite() && x >= 0.0, key, || format!("{what} is {x}: it must be finite and at least 0"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bounded_values_refuse_what_breaks_their_rule_and_write_the_plain_number() {
        assert_eq!(LearningRate::try_from(1e-30).map(LearningRate::get), Ok(1e-30));
        for v in [0.0, -1e-4, f64::INFINITY, f64::NAN] {
            assert!(LearningRate::try_from(v).unwrap_err().ends_with("is not a learning rate: it must be positive and finite"), "{v}");
        }
        assert!(UnitInterval::try_from(1.0).is_ok() && UnitInterval::try_from(0.0).is_err() && UnitInterval::try_from(1.0 + 1e-12).is_err());
        assert_eq!(serde_json::to_string(&UnitInterval::new(0.99)).unwrap(), "0.99");
        let read: UnitInterval = serde_json::from_str("0.005").unwrap();
        assert_eq!(read.get(), 0.005);
        assert!(serde_json::from_str::<UnitInterval>("1.5").unwrap_err().to_string().contains("1.5 is not in (0, 1]"));
    }

    #[test]
    fn a_distinct_list_refuses_a_value_listed_twice() {
        assert_eq!(&*Distinct::try_from(vec![0u64, 1, 2]).unwrap(), &[0, 1, 2]);
        assert_eq!(Distinct::try_from(vec![0.5, 1.0, 0.5]).unwrap_err(), "0.5 is listed twice: two runs would share one id");
        assert_eq!(serde_json::to_string(&Distinct::try_from(vec![3u64, 4]).unwrap()).unwrap(), "[3,4]");
    }

    #[test]
    fn each_rule_holds_at_its_bounds_and_fails_past_them() {
        assert!(non_negative("sigma", "σ", 0.0).is_ok());
        assert_eq!(non_negative("sigma", "σ", -0.5).unwrap_err().message, "σ is -0.5: it must be finite and at least 0");
    }
}
