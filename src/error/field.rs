//! One bad field of a parameter set: the key as the user wrote it, the value, what is allowed.

/// A parameter whose value is out of its range, or a key that cannot be used: the key (or flag)
/// as the user wrote it, the value as written, and what is allowed.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct FieldError {
    pub field: String,
    pub value: String,
    pub allowed: String,
}

impl std::fmt::Display for FieldError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} = {} is out of range: {}",
            self.field, self.value, self.allowed
        )
    }
}
