//! One bad field of a parameter set: the key as the user wrote it, the value, what is allowed.

/// The most characters of a key or value a message echoes; longer text is cut with `…`.
pub const MAX_ECHO_CHARS: usize = 60;

/// A parameter whose value is out of its range, or a key that cannot be used: the key (or flag)
/// as the user wrote it, the value as written, and what is allowed.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub struct FieldError {
    pub field: String,
    pub value: String,
    pub allowed: String,
    /// What is wrong, which decides how the message reads.
    pub problem: FieldProblem,
}

/// What is wrong with a field.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub enum FieldProblem {
    /// A value outside its range: `field = value is out of range: allowed`.
    #[default]
    OutOfRange,
    /// A value (or a `--set`) not written the way the field takes it: `field = value must be
    /// written as allowed` (`field must be written as allowed` without a value).
    WrongForm,
    /// A key or section that cannot be used where it stands (unknown, or outside any section):
    /// `field: value; allowed`, then the nearest known key or section when one is near.
    Key { suggestion: Option<String> },
    /// A range that other fields leave empty: `field = value: no value is admissible: allowed`,
    /// where `allowed` names those fields.
    NoAdmissibleValue,
}

impl FieldError {
    /// A value outside its range.
    pub fn out_of_range(
        field: impl Into<String>,
        value: impl Into<String>,
        allowed: impl Into<String>,
    ) -> Self {
        Self::new(field, value, allowed, FieldProblem::OutOfRange)
    }

    /// A value not written the way the field takes it (`allowed`: how to write it).
    pub fn wrong_form(
        field: impl Into<String>,
        value: impl Into<String>,
        allowed: impl Into<String>,
    ) -> Self {
        Self::new(field, value, allowed, FieldProblem::WrongForm)
    }

    /// A key or section that cannot be used: `what` says why ("unknown key"), `allowed` what
    /// there is, `suggestion` the nearest known name.
    pub fn key(
        field: impl Into<String>,
        what: impl Into<String>,
        allowed: impl Into<String>,
        suggestion: Option<String>,
    ) -> Self {
        Self::new(field, what, allowed, FieldProblem::Key { suggestion })
    }

    /// A range that other fields leave empty (`why`: which fields, and what to change).
    pub fn no_admissible_value(
        field: impl Into<String>,
        value: impl Into<String>,
        why: impl Into<String>,
    ) -> Self {
        Self::new(field, value, why, FieldProblem::NoAdmissibleValue)
    }

    fn new(
        field: impl Into<String>,
        value: impl Into<String>,
        allowed: impl Into<String>,
        problem: FieldProblem,
    ) -> Self {
        Self {
            field: field.into(),
            value: value.into(),
            allowed: allowed.into(),
            problem,
        }
    }
}

impl std::fmt::Display for FieldError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let field = echo(&self.field);
        let value = echo(&self.value);
        let allowed = &self.allowed;
        match &self.problem {
            FieldProblem::OutOfRange => write!(f, "{field} = {value} is out of range: {allowed}"),
            FieldProblem::WrongForm if value.is_empty() => {
                write!(f, "{field} must be written as {allowed}")
            }
            FieldProblem::WrongForm => write!(f, "{field} = {value} must be written as {allowed}"),
            FieldProblem::Key { suggestion } => {
                write!(f, "{field}: {value}; {allowed}")?;
                match suggestion {
                    Some(s) => write!(f, "; did you mean `{s}`?"),
                    None => Ok(()),
                }
            }
            FieldProblem::NoAdmissibleValue => {
                write!(f, "{field} = {value}: no value is admissible: {allowed}")
            }
        }
    }
}

/// `text` as a message echoes it: control characters escaped (`\n`), at most
/// [`MAX_ECHO_CHARS`] characters, a longer text cut with `…`.
pub fn echo(text: &str) -> String {
    let mut out = String::new();
    for (count, c) in text.chars().enumerate() {
        if count == MAX_ECHO_CHARS {
            out.push('…');
            break;
        }
        if c.is_control() {
            out.extend(c.escape_default());
        } else {
            out.push(c);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn echo_escapes_control_characters_and_cuts_long_text() {
        assert_eq!(echo("a\nb\u{7}"), "a\\nb\\u{7}");
        assert_eq!(
            echo(&"x".repeat(MAX_ECHO_CHARS)),
            "x".repeat(MAX_ECHO_CHARS)
        );
        assert_eq!(
            echo(&"é".repeat(1000)),
            format!("{}…", "é".repeat(MAX_ECHO_CHARS))
        );
    }
}
