//! The validation of one setting, a row's last word in the settings table: the [`Rule`] a value
//! must keep, checked for every row before a run builds anything ([`Checked`]). Checks that
//! tie settings together (a buffer that holds a minibatch, lambda and its learning) are the
//! run's (`train::run`).

/// What a setting's value must be.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Rule {
    /// Anything its type parses.
    Any,
    /// A count of at least 1.
    AtLeast1,
    /// A finite number > 0.
    Positive,
    /// A finite number >= 0.
    NonNegative,
    /// In `(0, 1]` (a Polyak rate).
    OpenUnit,
    /// In `[0, 1]` (a discount).
    Unit,
    /// A finite number (when set).
    Finite,
    /// A number, infinities allowed, not NaN (when set).
    NotNan,
    /// One or more layer sizes, each at least 1.
    Layers,
}

impl Rule {
    /// What a value must be, as the error and the docs say it (`""` for [`Rule::Any`]).
    pub fn text(self) -> &'static str {
        match self {
            Rule::Any => "",
            Rule::AtLeast1 => "at least 1",
            Rule::Positive => "a finite number > 0",
            Rule::NonNegative => "a finite number >= 0",
            Rule::OpenUnit => "in (0, 1]",
            Rule::Unit => "in [0, 1]",
            Rule::Finite => "a finite number",
            Rule::NotNan => "a number (not NaN)",
            Rule::Layers => "one or more layer sizes >= 1",
        }
    }
}

/// A setting's type under the rules it can keep.
pub trait Checked {
    /// Whether the value keeps `rule`; `None` where the rule does not apply to this type (a
    /// table error, which a test finds).
    fn keeps(&self, rule: Rule) -> Option<bool>;
}

impl Checked for f64 {
    fn keeps(&self, rule: Rule) -> Option<bool> {
        let x = *self;
        Some(match rule {
            Rule::Any => true,
            Rule::Positive => x > 0.0 && x.is_finite(),
            Rule::NonNegative => x >= 0.0 && x.is_finite(),
            Rule::OpenUnit => x > 0.0 && x <= 1.0,
            Rule::Unit => (0.0..=1.0).contains(&x),
            Rule::Finite => x.is_finite(),
            Rule::NotNan => !x.is_nan(),
            Rule::AtLeast1 | Rule::Layers => return None,
        })
    }
}

impl Checked for Option<f64> {
    fn keeps(&self, rule: Rule) -> Option<bool> {
        match self {
            Some(x) => x.keeps(rule),
            None => 0.0.keeps(rule).map(|_| true),
        }
    }
}

macro_rules! counts {
    ($($t:ty),*) => {$(
        impl Checked for $t {
            fn keeps(&self, rule: Rule) -> Option<bool> {
                match rule {
                    Rule::Any => Some(true),
                    Rule::AtLeast1 => Some(*self >= 1),
                    _ => None,
                }
            }
        }
    )*};
}
counts!(usize, u64);

impl Checked for Vec<usize> {
    fn keeps(&self, rule: Rule) -> Option<bool> {
        match rule {
            Rule::Any => Some(true),
            Rule::Layers => Some(!self.is_empty() && !self.contains(&0)),
            _ => None,
        }
    }
}

/// Types that keep only [`Rule::Any`]: their parser is their check.
macro_rules! parsed {
    ($($t:ty),*) => {$(
        impl Checked for $t {
            fn keeps(&self, rule: Rule) -> Option<bool> {
                (rule == Rule::Any).then_some(true)
            }
        }
    )*};
}
parsed!(
    String,
    Option<std::path::PathBuf>,
    crate::train::settings::LambdaArg,
    rac_core::DensityExtension,
    crate::train::settings::DeviceArg,
    crate::train::settings::SaveBuffer,
    rac_agent::learner::config::UpdateOrder,
    crate::train::settings::PlacementArg
);
