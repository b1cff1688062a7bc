//! TOML configuration (engineering units in the key names) → validated SI [`crate::Params`].
