//! `--lambda`: a number or `auto`.

use anyhow::Result;
use serde::{Deserialize, Serialize};

/// Lambda as given: a number (fixed, as in the paper) or `"auto"` (learned, see
/// `rac_agent::temperature`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum LambdaArg {
    /// A fixed lambda.
    Value(f64),
    /// A word: `auto` (anything else is refused by [`LambdaArg::fixed`]).
    Word(String),
}

impl LambdaArg {
    /// Parses `--lambda`: a number or `auto`.
    pub fn parse(text: &str) -> Result<Self, String> {
        match text.trim() {
            "auto" => Ok(LambdaArg::Word("auto".into())),
            t => t
                .parse::<f64>()
                .map(LambdaArg::Value)
                .map_err(|_| format!("'{t}' is neither a number nor `auto`")),
        }
    }

    /// `Some(value)` for a fixed lambda, `None` for `auto`; any other word is an error.
    pub fn fixed(&self) -> Result<Option<f64>> {
        match self {
            LambdaArg::Value(v) => Ok(Some(*v)),
            LambdaArg::Word(w) if w == "auto" => Ok(None),
            LambdaArg::Word(w) => {
                anyhow::bail!("lambda = \"{w}\" is neither a number nor \"auto\"")
            }
        }
    }
}
