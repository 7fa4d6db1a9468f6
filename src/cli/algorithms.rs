//! `marrt algorithms`: every registered solver, what it does, its capabilities, objectives and
//! parameters.

use std::process::ExitCode;

use clap::Args;

/// Arguments of `marrt algorithms`.
#[derive(Args, Debug)]
pub struct AlgorithmsArgs {
    /// Only this algorithm.
    pub name: Option<String>,
}

/// Prints the registry.
pub fn run(args: AlgorithmsArgs) -> anyhow::Result<ExitCode> {
    let solvers: Vec<&dyn marrt::Solver> = match &args.name {
        Some(n) => vec![marrt::algorithms::find(n)?],
        None => marrt::algorithms::REGISTRY.to_vec(),
    };
    // The names' column is as wide as the longest name, so every description lines up.
    let width = solvers.iter().map(|s| s.name().len()).max().unwrap_or(0);
    let indent = " ".repeat(width + 1);
    let mut text = String::new();
    for s in solvers {
        let objectives: Vec<&str> = s.objectives().iter().map(|o| o.name()).collect();
        text += &format!("{:<width$} {}\n", s.name(), s.description());
        text += &format!("{indent}capabilities: {}\n", s.capabilities());
        text += &format!("{indent}objectives: {}\n", objectives.join(", "));
        for p in s.params() {
            let setting = format!("{}={}", p.name, p.default);
            text += &format!("{indent}-P {setting:<26} {}\n", p.help);
        }
        text += "\n";
    }
    super::print_stdout(&text)?;
    Ok(ExitCode::SUCCESS)
}
