//! `gearscope parameters`: every user parameter from the one parameter table — config key, unit,
//! default (Table 1), allowed range, meaning — as text, as the Markdown table of docs/parameters.md, or as a
//! commented TOML file of the values in use.

use gearscope::config::parameter_table::{self, Section};

#[derive(Debug, Clone, Default, clap::Args)]
pub struct Args {
    /// Print the parameter table of docs/parameters.md (Markdown).
    #[arg(long, conflicts_with = "toml")]
    pub markdown: bool,
    /// Print the parameters in use (the config file with `--config` and `--set` applied) as a
    /// commented TOML file.
    #[arg(long)]
    pub toml: bool,
}

pub fn run(args: &Args, params: &gearscope::Params) -> anyhow::Result<()> {
    if args.markdown {
        return super::emit(&parameter_table::markdown());
    }
    if args.toml {
        return super::emit(&gearscope::config::to_toml(params)?);
    }
    let mut out = String::new();
    for section in Section::ALL {
        out.push_str(&format!("[{}]  {}\n", section.name(), section.doc()));
        for spec in section.parameters() {
            out.push_str(&format!(
                "  {:<34} {:>12} {:<10} allowed {}\n",
                spec.name(),
                spec.format_shown(spec.shown(params)),
                spec.unit,
                spec.allowed(params)
            ));
        }
    }
    super::emit(&out)
}
