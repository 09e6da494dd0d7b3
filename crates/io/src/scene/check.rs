//! The collector of physical problems found after parsing: each check reports the key
//! path of the offending value, the value, and what was expected.

/// Collects problems with their key paths.
#[derive(Default)]
pub(crate) struct Checker {
    stack: Vec<String>,
    /// `(key path, message)` pairs in the order found.
    pub(crate) problems: Vec<(String, String)>,
}

impl Checker {
    /// Runs `f` with `key` appended to the current path.
    pub(crate) fn at<R>(&mut self, key: &str, f: impl FnOnce(&mut Checker) -> R) -> R {
        self.stack.push(key.to_string());
        let r = f(self);
        self.stack.pop();
        r
    }

    /// Runs `f` with list index `n` appended to the current path.
    pub(crate) fn index<R>(&mut self, n: usize, f: impl FnOnce(&mut Checker) -> R) -> R {
        self.stack.push(format!("[{n}]"));
        let r = f(self);
        self.stack.pop();
        r
    }

    /// The path of `key` below the current path (`key` empty: the current path).
    pub(crate) fn path(&self, key: &str) -> String {
        let mut s = String::new();
        for seg in self
            .stack
            .iter()
            .map(String::as_str)
            .chain((!key.is_empty()).then_some(key))
        {
            if !s.is_empty() && !seg.starts_with('[') {
                s.push('.');
            }
            s.push_str(seg);
        }
        if s.is_empty() { ".".into() } else { s }
    }

    /// Records a problem at `key` below the current path.
    pub(crate) fn error(&mut self, key: &str, message: impl Into<String>) {
        let p = self.path(key);
        self.problems.push((p, message.into()));
    }

    /// `value` must be a finite number greater than zero.
    pub(crate) fn positive(&mut self, key: &str, value: f64, what: &str) {
        if !(value.is_finite() && value > 0.0) {
            self.error(
                key,
                format!("{value} is not allowed; expected a positive {what}"),
            );
        }
    }

    /// `value` must be a finite number, zero or more.
    pub(crate) fn non_negative(&mut self, key: &str, value: f64, what: &str) {
        if !(value.is_finite() && value >= 0.0) {
            self.error(
                key,
                format!("{value} is not allowed; expected a {what} of zero or more"),
            );
        }
    }

    /// `value` must be finite.
    pub(crate) fn finite(&mut self, key: &str, value: f64, what: &str) {
        if !value.is_finite() {
            self.error(
                key,
                format!("{value} is not allowed; expected a finite {what}"),
            );
        }
    }

    /// `value` must lie in the closed interval `[lo, hi]`.
    pub(crate) fn in_closed(&mut self, key: &str, value: f64, lo: f64, hi: f64, what: &str) {
        if !(value >= lo && value <= hi) {
            self.error(
                key,
                format!("{value} is not allowed; expected a {what} in [{lo}, {hi}]"),
            );
        }
    }
}
