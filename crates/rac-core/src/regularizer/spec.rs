//! The regularizer spec language used by the CLI and the configs.
//!
//! ```text
//! spec    := term ('+' term)*                       weighted sum (Proposition 1)
//! term    := factor ('*' factor)*                   exactly one factor is a regularizer
//! factor  := number | family | '(' spec ')'
//! family  := name ['(' key '=' number (',' key '=' number)* ')']
//!          | 'min' '(' spec ',' spec (',' spec)* ')' pointwise minimum (Proposition 1)
//! number  := decimal | 'pi' | 'e', optionally '/' number
//! ```
//! Names: `shannon`; `tsallis(k, q)`; `exp(k, q)`; `cos(theta)`; `sin(theta)`; and the presets
//! `min`, `poly`, `mix` of Section 5.1 (a bare `tsallis`, `cos`, `exp` are the presets too).
//! Examples: `tsallis(q=3, k=2)`, `0.5*tsallis + shannon`, `min(shannon, tsallis(k=2))`.

use std::sync::Arc;

use super::presets::preset;
use super::WeightedSum;
use super::{Cosine, Exponential, Min, ParamError, Shannon, SharedRegularizer, Sine, Tsallis};

/// A spec that does not parse, or names invalid parameters. `position` is a 0-based byte offset.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("bad regularizer spec at position {position}: expected {expected}, found {found}\n  {spec}\n  {caret}")]
pub struct SpecError {
    /// The whole spec string.
    pub spec: String,
    /// Byte offset of the error.
    pub position: usize,
    /// What the parser expected there.
    pub expected: String,
    /// What it found there.
    pub found: String,
    caret: String,
}

impl SpecError {
    fn new(
        spec: &str,
        position: usize,
        expected: impl Into<String>,
        found: impl Into<String>,
    ) -> Self {
        Self {
            spec: spec.to_string(),
            position,
            expected: expected.into(),
            found: found.into(),
            caret: format!("{}^", " ".repeat(position)),
        }
    }
}

/// Parses a regularizer spec (see the module docs for the grammar).
pub fn parse_spec(spec: &str) -> Result<SharedRegularizer, SpecError> {
    let mut p = Parser { src: spec, pos: 0 };
    let reg = p.spec()?;
    p.skip_ws();
    if p.pos < spec.len() {
        return Err(p.error("'+', '*' or the end of the spec"));
    }
    Ok(reg)
}

const FAMILIES: &str = "shannon, tsallis, exp, cos, sin, min, poly, mix, a number or '('";

struct Parser<'a> {
    src: &'a str,
    pos: usize,
}

enum Factor {
    Number(f64),
    Reg(SharedRegularizer),
}

impl<'a> Parser<'a> {
    fn rest(&self) -> &'a str {
        &self.src[self.pos..]
    }
    fn skip_ws(&mut self) {
        let trimmed = self.rest().trim_start();
        self.pos = self.src.len() - trimmed.len();
    }
    fn peek(&mut self) -> Option<char> {
        self.skip_ws();
        self.rest().chars().next()
    }
    fn found(&mut self) -> String {
        match self.peek() {
            None => "the end of the spec".into(),
            Some(_) => {
                let word: String = self.rest().chars().take(12).collect();
                format!("'{word}'")
            }
        }
    }
    fn error(&mut self, expected: &str) -> SpecError {
        let found = self.found();
        SpecError::new(self.src, self.pos, expected, found)
    }
    fn eat(&mut self, c: char) -> bool {
        if self.peek() == Some(c) {
            self.pos += c.len_utf8();
            true
        } else {
            false
        }
    }
    fn expect(&mut self, c: char) -> Result<(), SpecError> {
        if self.eat(c) {
            Ok(())
        } else {
            Err(self.error(&format!("'{c}'")))
        }
    }
    fn ident(&mut self) -> Option<(usize, &'a str)> {
        self.skip_ws();
        let start = self.pos;
        let len = self
            .rest()
            .find(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
            .unwrap_or(self.rest().len());
        if len == 0 || !self.rest().starts_with(|c: char| c.is_ascii_alphabetic()) {
            return None;
        }
        self.pos += len;
        Some((start, &self.src[start..start + len]))
    }

    fn spec(&mut self) -> Result<SharedRegularizer, SpecError> {
        let start = self.pos;
        let mut terms = vec![self.term()?];
        while self.eat('+') {
            terms.push(self.term()?);
        }
        if terms.len() == 1 && terms[0].0 == 1.0 {
            return Ok(terms.remove(0).1);
        }
        WeightedSum::new(terms)
            .map(|s| Arc::new(s) as SharedRegularizer)
            .map_err(|e| self.param_error(start, e))
    }

    fn term(&mut self) -> Result<(f64, SharedRegularizer), SpecError> {
        let start = self.pos;
        let mut weight = 1.0;
        let mut reg = None;
        loop {
            let at = self.pos;
            match self.factor()? {
                Factor::Number(w) => weight *= w,
                Factor::Reg(r) if reg.is_none() => reg = Some(r),
                Factor::Reg(_) => {
                    return Err(SpecError::new(
                        self.src,
                        at,
                        "a number (a product may hold only one regularizer)",
                        "a second regularizer",
                    ))
                }
            }
            if !self.eat('*') {
                break;
            }
        }
        if weight < 0.0 || !weight.is_finite() {
            return Err(SpecError::new(
                self.src,
                start,
                "a weight >= 0",
                weight.to_string(),
            ));
        }
        match reg {
            Some(r) => Ok((weight, r)),
            None => Err(SpecError::new(
                self.src,
                start,
                "a regularizer in this term",
                "only numbers",
            )),
        }
    }

    fn factor(&mut self) -> Result<Factor, SpecError> {
        match self.peek() {
            Some('(') => {
                self.pos += 1;
                let r = self.spec()?;
                self.expect(')')?;
                Ok(Factor::Reg(r))
            }
            Some(c) if c.is_ascii_digit() || c == '.' => Ok(Factor::Number(self.number()?)),
            Some(_) => {
                let save = self.pos;
                match self.ident() {
                    Some((_, "pi")) | Some((_, "e")) => {
                        self.pos = save;
                        Ok(Factor::Number(self.number()?))
                    }
                    Some((at, name)) => Ok(Factor::Reg(self.family(at, name)?)),
                    None => Err(self.error(FAMILIES)),
                }
            }
            None => Err(self.error(FAMILIES)),
        }
    }

    fn number(&mut self) -> Result<f64, SpecError> {
        self.skip_ws();
        let start = self.pos;
        let value = if let Some((_, word)) = self.ident() {
            match word {
                "pi" => std::f64::consts::PI,
                "e" => std::f64::consts::E,
                _ => {
                    self.pos = start;
                    return Err(self.error("a number"));
                }
            }
        } else {
            let len = self
                .rest()
                .find(|c: char| !(c.is_ascii_digit() || matches!(c, '.' | 'e' | 'E' | '-' | '+')))
                .unwrap_or(self.rest().len());
            // Do not swallow a following '+' or '-' unless it is an exponent sign.
            let text = &self.rest()[..len];
            let mut end = 0;
            for (i, ch) in text.char_indices() {
                if (ch == '+' || ch == '-')
                    && !(i > 0 && matches!(text.as_bytes()[i - 1], b'e' | b'E'))
                {
                    break;
                }
                end = i + ch.len_utf8();
            }
            let text = &text[..end];
            let v: f64 = text.parse().map_err(|_| self.error("a number"))?;
            self.pos += end;
            v
        };
        if self.eat('/') {
            let d = self.number()?;
            return Ok(value / d);
        }
        Ok(value)
    }

    fn family(&mut self, at: usize, name: &str) -> Result<SharedRegularizer, SpecError> {
        if name == "min" && self.peek() == Some('(') {
            self.pos += 1;
            let mut reg = self.spec()?;
            self.expect(',')?;
            loop {
                let other = self.spec()?;
                reg = Arc::new(Min::new(reg, other));
                if !self.eat(',') {
                    break;
                }
            }
            self.expect(')')?;
            return Ok(reg);
        }
        let keys: &[&str] = match name {
            "tsallis" | "exp" => &["k", "q"],
            "cos" | "sin" => &["theta"],
            "shannon" | "min" | "poly" | "mix" => &[],
            _ => {
                return Err(SpecError::new(
                    self.src,
                    at,
                    "a regularizer name (shannon, tsallis, exp, cos, sin, min, poly, mix)",
                    format!("'{name}'"),
                ))
            }
        };
        let args = if self.peek() == Some('(') {
            self.pos += 1;
            self.args(name, keys)?
        } else {
            Vec::new()
        };
        if args.is_empty() {
            if let Some(r) = preset(name) {
                return Ok(r);
            }
        }
        let get = |key: &str, default: f64| {
            args.iter()
                .find(|(k, _)| k == key)
                .map(|(_, v)| *v)
                .unwrap_or(default)
        };
        let built: Result<SharedRegularizer, ParamError> = match name {
            "tsallis" => Tsallis::new(get("k", 0.5), get("q", 2.0)).map(|r| Arc::new(r) as _),
            "exp" => Exponential::new(get("k", 0.0), get("q", std::f64::consts::E))
                .map(|r| Arc::new(r) as _),
            "cos" => {
                Cosine::new(get("theta", std::f64::consts::FRAC_PI_2)).map(|r| Arc::new(r) as _)
            }
            "sin" => Sine::new(get("theta", 1.0)).map(|r| Arc::new(r) as _),
            "shannon" => Ok(Arc::new(Shannon)),
            _ => unreachable!("names without parameters are presets"),
        };
        built.map_err(|e| self.param_error(at, e))
    }

    fn args(&mut self, name: &str, keys: &[&str]) -> Result<Vec<(String, f64)>, SpecError> {
        let mut args: Vec<(String, f64)> = Vec::new();
        if self.eat(')') {
            return Ok(args);
        }
        loop {
            let expected = if keys.is_empty() {
                format!("')' ({name} takes no parameters)")
            } else {
                format!("a parameter of {name} ({}) as key=value", keys.join(", "))
            };
            self.skip_ws();
            let at = self.pos;
            let key = match self.ident() {
                Some((_, k)) if keys.contains(&k) => k.to_string(),
                _ => {
                    self.pos = at;
                    return Err(self.error(&expected));
                }
            };
            if args.iter().any(|(k, _)| *k == key) {
                return Err(SpecError::new(
                    self.src,
                    at,
                    "each parameter once",
                    format!("'{key}' twice"),
                ));
            }
            self.expect('=')?;
            let v = self.number()?;
            args.push((key, v));
            if self.eat(')') {
                return Ok(args);
            }
            if !self.eat(',') {
                return Err(self.error("',' or ')'"));
            }
        }
    }

    fn param_error(&self, at: usize, e: ParamError) -> SpecError {
        SpecError::new(
            self.src,
            at,
            format!("valid parameters ({})", e.requirement),
            format!("{} = {}", e.param, super::number(e.value)),
        )
    }
}
