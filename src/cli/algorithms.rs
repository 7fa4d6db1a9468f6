//! `marrt algorithms`: every registered solver, what it does, its capabilities, objectives and
//! parameters.

use std::process::ExitCode;

use clap::Args;

/// Arguments of `marrt algorithms`.
#[derive(Args, Debug)]
pub struct AlgorithmsArgs {
    /// Only this algorithm.
    pub name: Option<String>,
    /// Markdown instead: for each algorithm a heading, its description and its block of
    /// `docs/algorithms.md` (objectives, capabilities and the table of its parameters, between
    /// `<!-- params:NAME -->` markers), generated from its declaration.
    #[arg(long)]
    pub markdown: bool,
}

/// Prints the registry.
pub fn run(args: AlgorithmsArgs) -> anyhow::Result<ExitCode> {
    let solvers: Vec<&dyn marrt::Solver> = match &args.name {
        Some(n) => vec![marrt::algorithms::find(n)?],
        None => marrt::algorithms::REGISTRY.to_vec(),
    };
    if args.markdown {
        let blocks: Vec<String> = solvers
            .iter()
            .map(|s| {
                let d = s.declaration();
                format!("## `{}`\n\n{}\n\n{}", d.name, d.description, d.markdown())
            })
            .collect();
        return super::print_stdout(&blocks.join("\n")).map(|()| ExitCode::SUCCESS);
    }
    // The names' column is as wide as the longest name, so every description lines up.
    let width = solvers.iter().map(|s| s.name().len()).max().unwrap_or(0);
    let indent = " ".repeat(width + 1);
    let mut text = String::new();
    for s in solvers {
        let d = s.declaration();
        text += &format!("{:<width$} {}\n", d.name, d.description);
        text += &format!("{indent}capabilities: {}\n", d.capabilities);
        text += &format!("{indent}objectives: {}\n", d.objective_names());
        for p in d.params {
            let setting = format!("{}={}", p.name, p.default);
            text += &format!(
                "{indent}-P {setting:<26} {} [{}]\n",
                p.help,
                p.kind.accepts()
            );
        }
        text += "\n";
    }
    super::print_stdout(&text)?;
    Ok(ExitCode::SUCCESS)
}
