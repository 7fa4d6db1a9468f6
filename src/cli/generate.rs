//! `marrt gen`: write the paper's instance set ([`marrt::generate`]), or a variant, as files or
//! JSON lines; or, with `--map`, a random Moving AI scenario of any size on a given map.

use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::{Context, bail};
use clap::Args;

use marrt::format::{instance_to_json_line, instance_to_json_pretty, load_map, scen_to_text};
use marrt::generate::{SetSpec, random_scenario};

/// Arguments of `marrt gen`.
#[derive(Args, Debug)]
pub struct GenArgs {
    /// The paper's set: sizes 10,30,50,70,90 × 1..10 agents, 10 % obstacles, separation 0.8
    /// (the defaults of the options below; they override it).
    #[arg(long)]
    pub paper: bool,
    /// Instances per (size, agents) combination (120 in the paper).
    #[arg(long, default_value_t = 120)]
    pub per_cell: usize,
    /// Master seed: the same arguments give byte-identical files everywhere.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Square grid sides, comma-separated.
    #[arg(long, value_delimiter = ',', default_value = "10,30,50,70,90")]
    pub sizes: Vec<u32>,
    /// Numbers of agents, comma-separated, or a range `1..10`.
    #[arg(long, default_value = "1..10", value_parser = parse_agents)]
    pub agents: AgentCounts,
    /// Share of cells that are obstacles.
    #[arg(long, default_value_t = 0.1)]
    pub obstacles: f64,
    /// Separation written into every instance.
    #[arg(long, default_value_t = 0.8, value_parser = super::args::parse_separation)]
    pub separation: f64,
    /// Instead of a set, a random scenario on this Moving AI `.map`: `--agents N` distinct
    /// starts and distinct goals in its largest connected component, written to `--out` as a
    /// `.scen` file.
    #[arg(long, value_name = "MAP", conflicts_with_all = ["paper", "per_cell", "sizes", "obstacles", "separation", "jsonl"])]
    pub map: Option<PathBuf>,
    /// Output directory: one file per instance, `paper-30x30-n05-017.json` (with `--map`, the
    /// `.scen` file to write).
    #[arg(long, value_name = "DIR", required_unless_present = "jsonl")]
    pub out: Option<PathBuf>,
    /// Write the set to stdout as JSON lines instead (for `marrt stream`).
    #[arg(long, conflicts_with = "out")]
    pub jsonl: bool,
    /// Threads (0 = all cores); the output does not depend on it.
    #[arg(long, default_value_t = 0)]
    pub threads: usize,
}

/// A list of agent counts.
#[derive(Clone, Debug)]
pub struct AgentCounts(pub Vec<usize>);

fn parse_agents(text: &str) -> Result<AgentCounts, String> {
    let bad = || format!("`{text}`: write agent counts as 1,2,5 or a range 1..10");
    if let Some((a, b)) = text.split_once("..") {
        let a: usize = a.trim().parse().map_err(|_| bad())?;
        let b: usize = b
            .trim()
            .trim_start_matches('=')
            .parse()
            .map_err(|_| bad())?;
        if a == 0 || b < a {
            return Err(bad());
        }
        return Ok(AgentCounts((a..=b).collect()));
    }
    let v: Vec<usize> = text
        .split(',')
        .map(|s| s.trim().parse().map_err(|_| bad()))
        .collect::<Result<_, _>>()?;
    if v.contains(&0) {
        return Err(bad());
    }
    Ok(AgentCounts(v))
}

/// Generates the set (in parallel; each instance depends only on its coordinates) and writes it.
pub fn run(args: GenArgs) -> anyhow::Result<ExitCode> {
    if let Some(map) = &args.map {
        return scenario(map, &args);
    }
    if args.per_cell == 0 {
        bail!("--per-cell must be at least 1");
    }
    if !(0.0..1.0).contains(&args.obstacles) {
        bail!("--obstacles {} must be in [0, 1)", args.obstacles);
    }
    let spec = SetSpec {
        sizes: args.sizes.clone(),
        agents: args.agents.0.clone(),
        per_cell: args.per_cell,
        seed: args.seed,
        obstacles: args.obstacles,
        separation: args.separation,
    };
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(args.threads)
        .build()?;
    let set = pool.install(|| spec.generate())?;
    if args.jsonl {
        let mut out = std::io::BufWriter::new(std::io::stdout().lock());
        let written = set
            .iter()
            .try_for_each(|inst| writeln!(out, "{}", instance_to_json_line(inst)))
            .and_then(|()| out.flush());
        return match written {
            // A closed stdout (`| head`) ends the command quietly; any other error fails it.
            Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => {
                Err(anyhow::Error::new(e).context("cannot write the instances to stdout"))
            }
            _ => Ok(ExitCode::SUCCESS),
        };
    }
    let dir = args.out.expect("clap requires --out without --jsonl");
    std::fs::create_dir_all(&dir).with_context(|| format!("cannot create {}", dir.display()))?;
    for inst in &set {
        let path = dir.join(format!("{}.json", inst.name()));
        std::fs::write(&path, instance_to_json_pretty(inst))
            .with_context(|| format!("cannot write {}", path.display()))?;
    }
    eprintln!(
        "marrt gen: wrote {} instances to {}",
        set.len(),
        dir.display()
    );
    Ok(ExitCode::SUCCESS)
}

/// `marrt gen --map`: one random scenario, written as a `.scen` file.
fn scenario(map: &std::path::Path, args: &GenArgs) -> anyhow::Result<ExitCode> {
    let &[agents] = args.agents.0.as_slice() else {
        bail!("--map needs one number of agents: --agents N");
    };
    let out = args
        .out
        .as_ref()
        .expect("clap requires --out without --jsonl");
    let grid = std::sync::Arc::new(load_map(map)?);
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(args.threads)
        .build()?;
    let agents = pool
        .install(|| random_scenario(&grid, agents, args.seed))
        .with_context(|| format!("{}", map.display()))?;
    let name = map
        .file_name()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    let text = scen_to_text(
        &name,
        &grid,
        agents.iter().map(|a| (a.start, a.goal, a.optimal)),
    );
    std::fs::write(out, text).with_context(|| format!("cannot write {}", out.display()))?;
    eprintln!(
        "marrt gen: wrote {} agents on {} to {}",
        agents.len(),
        map.display(),
        out.display()
    );
    Ok(ExitCode::SUCCESS)
}
