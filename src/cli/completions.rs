//! `marrt completions SHELL`: the shell's completion script for every subcommand and flag.

use std::process::ExitCode;

use clap::{Args, CommandFactory, ValueEnum};

/// A shell `marrt completions` writes a script for.
#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum Shell {
    /// Bash: `source <(marrt completions bash)`.
    Bash,
    /// Zsh: write it as `_marrt` into a folder of `$fpath`.
    Zsh,
    /// Fish: write it to `~/.config/fish/completions/marrt.fish`.
    Fish,
}

/// Arguments of `marrt completions`.
#[derive(Args, Debug)]
pub struct CompletionsArgs {
    /// The shell.
    #[arg(value_enum)]
    pub shell: Shell,
}

/// Prints the completion script on stdout.
pub fn run(args: CompletionsArgs) -> anyhow::Result<ExitCode> {
    let shell = match args.shell {
        Shell::Bash => clap_complete::Shell::Bash,
        Shell::Zsh => clap_complete::Shell::Zsh,
        Shell::Fish => clap_complete::Shell::Fish,
    };
    let mut script = Vec::new();
    clap_complete::generate(shell, &mut super::Cli::command(), "marrt", &mut script);
    super::print_stdout(&String::from_utf8_lossy(&script))?;
    Ok(ExitCode::SUCCESS)
}
