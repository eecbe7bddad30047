//! `imitate experiment`: the report's experiments (§5.4, Figures 5.5–5.8).

use std::io::IsTerminal;
use std::path::PathBuf;
use std::sync::Mutex;

use clap::Args;

use imitate::learning::curve::{LearningCurve, mean_curve};
use imitate::learning::experiment::{ExperimentConfig, Progress, run_experiment};
use imitate::learning::report;

use super::{CliError, NamesChoice, companion, load_catalog, print_json, read_file};

#[derive(Debug, Args)]
pub struct ExperimentArgs {
    /// Which cases of Tables 5.1/5.2 to run, e.g. `1,2,3`.
    #[arg(long, value_delimiter = ',')]
    cases: Option<Vec<u8>>,
    /// Runs per case (default: the configuration's, 20 for the report's protocol).
    #[arg(long)]
    runs: Option<usize>,
    /// The experiment's seed; the same seed prints the same table.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// A JSON configuration of cases and hyper-parameters (see the README); with `--domain`,
    /// default: the domain file's companion `<name>-protocol.json`.
    #[arg(long)]
    config: Option<PathBuf>,
    /// The domain whose catalog and protocol to run (docs/domains.md); default: the
    /// household and the report's protocol.
    #[arg(long)]
    domain: Option<PathBuf>,
    /// The catalog of `--domain`'s tasks; default: its companion `<name>-catalog.json`.
    #[arg(long, requires = "domain")]
    catalog: Option<PathBuf>,
    /// The reduced protocol for smoke tests: both phases and every group, 2 runs a case.
    #[arg(long)]
    quick: bool,
    /// Write report.json, report.md, SVG charts, each case's learning curve (SVG and CSV) and
    /// every run's final network here.
    #[arg(long)]
    out: Option<PathBuf>,
    /// How the imitator's objects are named (default: the configuration's, fresh names and a
    /// shuffled order in every scenario and instance).
    #[arg(long, value_enum)]
    names: Option<NamesChoice>,
    /// Threads, at least 1 (default: every core); results do not depend on it.
    #[arg(long, value_parser = clap::builder::RangedU64ValueParser::<usize>::new().range(1..))]
    threads: Option<usize>,
    /// Print the report as JSON instead of the table.
    #[arg(long)]
    json: bool,
    /// The network's input (default: the configuration's): `matched` learns the
    /// correspondence itself, `assigned` and `pooled` count comparisons in bins.
    #[arg(long, value_enum)]
    input: Option<InputChoice>,
}

/// The inputs `--input` names.
#[derive(Debug, Clone, Copy, clap::ValueEnum)]
pub enum InputChoice {
    /// The matched network (learned pair costs under the cheapest matching).
    Matched,
    /// Bins over the assignment by agreement.
    Assigned,
    /// Bins over every agreeing pair.
    Pooled,
}

pub fn run(args: &ExperimentArgs) -> Result<(), CliError> {
    let catalog = load_catalog(args.domain.as_deref(), args.catalog.as_deref())?;
    // A domain's protocol sits beside it; the household's is the report's, built in.
    let household = catalog.domain().is_household();
    let config_path = args
        .config
        .clone()
        .or_else(|| args.domain.as_deref().map(|d| companion(d, "protocol")).filter(|p| !household || p.exists()));
    let mut config = match &config_path {
        Some(path) => serde_json::from_str::<ExperimentConfig>(&read_file(path)?)
            .map_err(|e| format!("{}: not a valid experiment configuration: {e}", path.display()))?,
        None if args.quick => ExperimentConfig::quick(),
        None => ExperimentConfig::report(),
    };
    if args.quick && config_path.is_some() {
        let quick = ExperimentConfig::quick();
        config.runs = quick.runs;
        config.phase1 = quick.phase1;
        config.phase2 = quick.phase2;
    }
    if let Some(cases) = &args.cases {
        config.select_cases(cases)?;
    }
    if let Some(input) = args.input {
        config.learning.input.kind = match input {
            InputChoice::Matched => imitate::network::InputKind::Matched,
            InputChoice::Assigned => imitate::network::InputKind::Assigned,
            InputChoice::Pooled => imitate::network::InputKind::Pooled,
        };
    }
    let shown: Vec<String> = catalog.domain().observed_links().map(str::to_owned).collect();
    if config.learning.links.is_empty() && !shown.is_empty() {
        // The network compares the relations between objects that the domain shows; only
        // the assigned input can.
        if config.learning.input.kind == imitate::network::InputKind::Assigned {
            config.learning.links = shown;
        } else {
            tracing::warn!(
                domain = %catalog.domain().name,
                "the {:?} input does not compare relations between objects: the network will not see them",
                config.learning.input.kind
            );
        }
    }
    if let Some(runs) = args.runs {
        config.runs = runs;
    }
    if let Some(names) = args.names {
        config.names = names.into();
    }
    let threads = args.threads.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, usize::from));
    let total = config.cases.len() * config.runs;
    let terminal = std::io::stderr().is_terminal();
    let status: Mutex<(usize, String)> = Mutex::new((0, String::new()));
    let progress = |event: Progress| {
        let Ok(mut status) = status.lock() else { return };
        match event {
            Progress::Phase { case, run, phase } => {
                status.1 = format!("case {case} run {run}: phase {phase}");
                if !terminal {
                    tracing::info!(case, run, phase, "phase started");
                }
            }
            Progress::RunDone { done, total } => {
                status.0 = done;
                if !terminal {
                    tracing::info!(done, total, "run finished");
                }
            }
        }
        if terminal {
            let width = 30;
            let filled = status.0 * width / total.max(1);
            eprint!(
                "\r[{}{}] {}/{} runs  {:<32}",
                "#".repeat(filled),
                ".".repeat(width - filled),
                status.0,
                total,
                status.1
            );
        }
    };
    // Learning curves cost a measurement at every network change; only `--out` writes them.
    let curves = args.out.is_some();
    let result = run_experiment(&catalog, &config, args.seed, threads, curves, &progress);
    if terminal {
        eprintln!();
    }
    let report = result?;
    if let Some(dir) = &args.out {
        std::fs::create_dir_all(dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
        let write = |name: &str, text: &str| {
            let path = dir.join(name);
            std::fs::write(&path, text).map_err(|e| format!("cannot write {}: {e}", path.display()))
        };
        write("report.json", &serde_json::to_string_pretty(&report)?)?;
        write("report.md", &report::markdown(&report))?;
        write("overall.svg", &report::svg_chart("Average reward over all runs", &report.all))?;
        write("overall-stable.svg", &report::svg_chart("Average reward over the stable runs", &report.stable))?;
        let networks = dir.join("networks");
        std::fs::create_dir_all(&networks).map_err(|e| format!("cannot create {}: {e}", networks.display()))?;
        for run in &report.runs {
            if let Some(network) = &run.network {
                network.save(&networks.join(format!("case-{}-run-{}.json", run.case, run.run)))?;
            }
        }
        for (case, (all, stable)) in &report.per_case {
            let runs: Vec<&LearningCurve> =
                report.runs.iter().filter(|r| r.case == *case).filter_map(|r| r.curve.as_ref()).collect();
            let curve = mean_curve(&runs, 100);
            let runs = report::counted(curve.runs, "run");
            let title = format!("Case {case}: what the greedy policies earn while they learn ({runs})");
            write(&format!("case-{case}-curve.svg"), &report::svg_curve(&title, &curve))?;
            write(&format!("case-{case}-curve.csv"), &report::curve_csv(&curve))?;
            write(&format!("case-{case}.svg"), &report::svg_chart(&format!("Case {case}, all runs"), all))?;
            write(
                &format!("case-{case}-stable.svg"),
                &report::svg_chart(&format!("Case {case}, stable runs"), stable),
            )?;
        }
    }
    if args.json {
        return print_json(&report);
    }
    say!("{}", report::text(&report));
    Ok(())
}
