//! TOML configuration (engineering units in the key names) → validated SI [`crate::Params`].

use crate::{Params, Result};
use std::path::Path;

/// Loads and validates a configuration file, or returns the paper's parameters when `path` is `None`.
pub fn load_or_default(path: Option<&Path>) -> Result<Params> {
    match path {
        None => Ok(Params::default()),
        Some(_p) => Err(crate::Error::Config(
            "config files are not supported yet".into(),
        )),
    }
}
