//! `--lambda`: a number or `auto`, or a comma-separated list of them (a population, one member
//! per value).

use anyhow::Result;
use serde::{Deserialize, Serialize};

/// Lambda as given: a number (fixed, as in the paper) or `"auto"` (learned, see
/// `rac_agent::learner::temperature`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum LambdaArg {
    /// A fixed lambda.
    Value(f64),
    /// A word: `auto` (anything else is refused by [`LambdaArg::fixed`]).
    Word(String),
    /// Several values (`--lambda 0.01,0.1,auto`, `lambda = [0.01, 0.1]`): a population with one
    /// member per value (`crate::train::population`).
    List(Vec<LambdaArg>),
}

impl LambdaArg {
    /// Parses `--lambda`: a number or `auto`, or a comma-separated list of them.
    pub fn parse(text: &str) -> Result<Self, String> {
        if text.contains(',') {
            return text
                .split(',')
                .map(Self::parse)
                .collect::<Result<Vec<_>, _>>()
                .map(LambdaArg::List);
        }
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
            LambdaArg::List(values) => anyhow::bail!(
                "lambda = {values:?} is a list: a list trains a population (one run per value), \
                 which only `rac-train` itself starts, not a single run"
            ),
        }
    }

    /// The values a population has one member for: the list's, or this one value.
    pub fn values(&self) -> Vec<LambdaArg> {
        match self {
            LambdaArg::List(values) => values.iter().flat_map(LambdaArg::values).collect(),
            one => vec![one.clone()],
        }
    }
}
