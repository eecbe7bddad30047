//! The subcommands of the `imitate` binary and how they print their results.

/// `println!` that returns an error instead of panicking when stdout is closed (`| head`).
macro_rules! say {
    ($($arg:tt)*) => {{
        use std::io::Write as _;
        writeln!(std::io::stdout().lock(), $($arg)*)?
    }};
}

mod domain;
mod evaluate;
mod experiment;
mod healthcheck;
pub mod net;
mod plan;
mod serve;
mod tasks;

use std::path::{Path, PathBuf};
use std::sync::Arc;

use clap::{Parser, Subcommand, ValueEnum};

use imitate::distance::{DistanceFunction, HandCodedDistance, RandomDistance};
use imitate::domain::Domain;
use imitate::task::catalog::Catalog;
use imitate::task::{Task, TaskSpec};
use imitate::world::{AgentSpec, AgentSpecFile};

/// The error type of every subcommand: printed as `error: …` with a non-zero exit.
pub type CliError = Box<dyn std::error::Error + Send + Sync>;

/// A robot learns a task from a demonstration given by someone with a different body.
#[derive(Debug, Parser)]
#[command(name = "imitate", version, about)]
pub struct Cli {
    /// How log lines (stderr) are written: `text` for people, `json` (one object a line) for
    /// a log collector.
    #[arg(long, global = true, env = "IMITATE_LOG_FORMAT", value_enum, default_value_t = LogFormat::Text)]
    log_format: LogFormat,
    #[command(subcommand)]
    command: Command,
}

/// The format of log lines.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum LogFormat {
    /// One line of text per event, with its span's fields.
    Text,
    /// One JSON object per event: timestamp, level, target, fields, and its spans' fields.
    Json,
}

impl Cli {
    /// The log format asked for.
    pub fn log_format(&self) -> LogFormat {
        self.log_format
    }
}

#[derive(Debug, Subcommand)]
enum Command {
    /// List the task catalog.
    Tasks(tasks::TasksArgs),
    /// Plan one task with a distance function and execute the policy in the simulator.
    Plan(plan::PlanArgs),
    /// Evaluate a distance function on the evaluation groups, or every network of a directory on one.
    Evaluate(evaluate::EvaluateArgs),
    /// Reproduce the report's experiments (Figures 5.5–5.8) and print the table.
    Experiment(experiment::ExperimentArgs),
    /// Check a domain file (docs/domains.md) and summarise what it declares.
    #[command(subcommand)]
    Domain(domain::DomainCommand),
    /// Fit and apply distance networks on example files.
    #[command(subcommand)]
    Net(net::NetCommand),
    /// Run the HTTP service.
    Serve(serve::ServeArgs),
    /// Run jobs of a shared database without serving requests.
    Work(serve::WorkArgs),
    /// Ask a server on this host for its health (exit 0 if healthy, 1 if not): a container's check.
    Healthcheck(healthcheck::HealthcheckArgs),
}

/// Which distance function to plan with.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum DistanceChoice {
    /// The report's hand-coded distance (§5.4).
    HandCoded,
    /// A fixed random value per state pair, seeded.
    Random,
}

impl DistanceChoice {
    /// The distance for tasks of `domain`: the hand-coded one with the domain's rules.
    fn build_in(self, seed: u64, domain: &Domain) -> Result<Box<dyn DistanceFunction>, CliError> {
        match self {
            DistanceChoice::HandCoded => Ok(Box::new(HandCodedDistance::for_domain(domain)?)),
            DistanceChoice::Random => Ok(Box::new(RandomDistance::new(seed))),
        }
    }
}

/// How `evaluate` and `experiment` name the imitator's objects.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum NamesChoice {
    /// Fresh names and a shuffled order in every scenario and instance (the default).
    Fresh,
    /// The catalog's names and order, only to compare.
    Given,
}

impl From<NamesChoice> for imitate::evaluate::Names {
    fn from(choice: NamesChoice) -> Self {
        match choice {
            NamesChoice::Fresh => imitate::evaluate::Names::Fresh,
            NamesChoice::Given => imitate::evaluate::Names::Given,
        }
    }
}

/// How `plan` and `evaluate` choose their distance: a baseline, or a saved network. (Each
/// command requires one of them with an argument group of its own, since `evaluate` has a
/// third choice, `--networks DIR`.)
#[derive(Debug, clap::Args)]
pub struct DistanceArgs {
    /// The distance function.
    #[arg(long, value_enum, conflicts_with = "network")]
    distance: Option<DistanceChoice>,
    /// A saved distance network (from `imitate experiment --out`) instead of a baseline.
    #[arg(long)]
    network: Option<std::path::PathBuf>,
    /// Seed of the random distance.
    #[arg(long, default_value_t = 1)]
    seed: u64,
}

impl DistanceArgs {
    /// The distance asked for, for tasks of `domain`.
    fn build_in(&self, domain: &Domain) -> Result<Box<dyn DistanceFunction>, CliError> {
        match (self.distance, &self.network) {
            (_, Some(path)) => Ok(Box::new(imitate::network::DistanceNetwork::load(path)?)),
            (Some(choice), None) => choice.build_in(self.seed, domain),
            (None, None) => Err("give --distance or --network".into()),
        }
    }
}

/// Runs one parsed command line.
pub fn run(cli: Cli) -> Result<(), CliError> {
    match cli.command {
        Command::Tasks(args) => tasks::run(&args),
        Command::Plan(args) => plan::run(&args),
        Command::Evaluate(args) => evaluate::run(&args),
        Command::Experiment(args) => experiment::run(&args),
        Command::Domain(command) => domain::run(command),
        Command::Net(command) => net::run(command),
        Command::Serve(args) => serve::run(args),
        Command::Work(args) => serve::run_work(args),
        Command::Healthcheck(args) => healthcheck::run(&args),
    }
}

/// Logs go to stderr, filtered by `RUST_LOG` (default: warnings, and info for `imitate`,
/// which includes the access log, target `imitate::access`), as text or JSON.
pub fn init_tracing(format: LogFormat) {
    let filter = tracing_subscriber::EnvFilter::try_from_default_env()
        .unwrap_or_else(|_| tracing_subscriber::EnvFilter::new("warn,imitate=info"));
    let builder = tracing_subscriber::fmt().with_env_filter(filter).with_writer(std::io::stderr);
    match format {
        LogFormat::Text => {
            let ansi = std::io::IsTerminal::is_terminal(&std::io::stderr());
            builder.with_ansi(ansi).init();
        }
        // The current span's fields (an access line's method, route and request id) are in
        // `span`; the list of all spans adds nothing here.
        LogFormat::Json => builder.json().with_current_span(true).with_span_list(false).init(),
    }
}

fn read_file(path: &Path) -> Result<String, CliError> {
    std::fs::read_to_string(path).map_err(|e| format!("cannot read {}: {e}", path.display()).into())
}

/// An agent file of `domain`'s actions, or the domain's imitator.
fn load_agent_in(path: Option<&Path>, domain: &Domain) -> Result<AgentSpec, CliError> {
    match path {
        None => Ok(AgentSpec::imitator_in(domain)),
        Some(path) => {
            let file: AgentSpecFile = serde_json::from_str(&read_file(path)?)
                .map_err(|e| format!("{}: not a valid agent: {e}", path.display()))?;
            AgentSpec::in_domain(domain, file.actions)
                .map_err(|e| format!("{}: not a valid agent: {e}", path.display()).into())
        }
    }
}

/// A domain file, checked; the household without one.
fn load_domain(path: Option<&Path>) -> Result<Arc<Domain>, CliError> {
    match path {
        None => Ok(Domain::household().clone()),
        Some(path) => Ok(Arc::new(read_domain(path)?)),
    }
}

/// The domain of a file: a domain file, or a PDDL domain description (a JSON object with
/// `pddl`, docs/domains.md), whose PDDL files are read into a domain file first.
fn read_domain(path: &Path) -> Result<Domain, CliError> {
    let text = read_file(path)?;
    let shown = path.display();
    match read_pddl_description(path, &text)? {
        // A fault the checker finds is in the PDDL files or in the description: name both.
        Some(file) => Domain::new(file).map_err(|e| format!("{shown} (with its PDDL files): {e}").into()),
        None => Domain::parse(&text).map_err(|e| format!("{shown}: {e}").into()),
    }
}

/// The domain file a PDDL domain description stands for; `None` for any other file, which
/// is left to the domain file's own reader (and its messages).
fn read_pddl_description(path: &Path, text: &str) -> Result<Option<imitate::domain::DomainFile>, CliError> {
    use imitate::domain::pddl::{PddlDomainFile, PddlSource, check_file_count, import};
    let shown = path.display().to_string();
    let is_description = serde_json::from_str::<serde_json::Value>(text).is_ok_and(|v| v.get("pddl").is_some());
    if !is_description {
        return Ok(None);
    }
    // Read again from the text, not from the value above: serde's message then gives the
    // line and column of a fault.
    let description: PddlDomainFile = serde_json::from_str(text)
        .map_err(|e| format!("{shown}: not a PDDL domain description (docs/domains.md, *PDDL domains*): {e}"))?;
    check_file_count(&shown, description.pddl.len()).map_err(|e| e.to_string())?;
    let base = path.parent().unwrap_or(Path::new("."));
    let mut texts = Vec::new();
    for file in &description.pddl {
        let pddl_path = base.join(file);
        let pddl_text = std::fs::read_to_string(&pddl_path)
            .map_err(|e| format!("{shown}: cannot read its PDDL file {}: {e}", pddl_path.display()))?;
        texts.push((pddl_path.display().to_string(), pddl_text));
    }
    let sources: Vec<PddlSource<'_>> = texts.iter().map(|(name, text)| PddlSource { name, text }).collect();
    Ok(Some(import(&shown, &description, &sources).map_err(|e| e.to_string())?))
}

/// The file that accompanies a domain file: `domains/kitchen.json` → `domains/kitchen-catalog.json`.
fn companion(domain: &Path, what: &str) -> PathBuf {
    let stem = domain.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
    domain.with_file_name(format!("{stem}-{what}.json"))
}

/// The catalog of a domain: the built-in household catalog without `--domain`; else
/// `--catalog FILE`, or the domain file's companion `<name>-catalog.json` beside it.
fn load_catalog(domain: Option<&Path>, catalog: Option<&Path>) -> Result<Catalog, CliError> {
    let Some(domain_path) = domain else {
        return match catalog {
            None => Ok(Catalog::builtin().clone()),
            Some(path) => Ok(Catalog::parse(&read_file(path)?).map_err(|e| format!("{}: {e}", path.display()))?),
        };
    };
    let domain = load_domain(Some(domain_path))?;
    let path = catalog.map_or_else(|| companion(domain_path, "catalog"), Path::to_path_buf);
    if catalog.is_none() && !path.exists() && domain.is_household() {
        // A household file (the shipped one, or a copy) without a catalog beside it: the
        // report's tasks, read in that file.
        return Ok(Catalog::builtin_in(&domain).map_err(|e| format!("{}: {e}", domain_path.display()))?);
    }
    let text = read_file(&path).map_err(|e| {
        format!("{e} (the catalog of domain {}: give --catalog FILE, or put it beside the domain file)", domain.name)
    })?;
    Ok(Catalog::parse_in(&text, &domain).map_err(|e| format!("{}: {e}", path.display()))?)
}

/// A catalog task by id, or a task file whose worlds are of `domain`.
fn load_task_in(id: Option<&str>, file: Option<&Path>, domain: &Arc<Domain>) -> Result<Task, CliError> {
    match (id, file) {
        (Some(id), None) => Catalog::builtin().get(id).cloned().ok_or_else(|| {
            format!("unknown task {id:?}; `imitate tasks` lists the catalog (another domain's: give --domain FILE)")
                .into()
        }),
        (None, Some(path)) => {
            let spec: TaskSpec = serde_json::from_str(&read_file(path)?)
                .map_err(|e| format!("{}: not a valid task: {e}", path.display()))?;
            spec.build_in(domain).map_err(|e| match &e {
                // Kinds the household does not know: most likely a task of another domain.
                imitate::task::TaskError::Environment {
                    source: imitate::world::EnvironmentError::UnknownKind(_),
                    ..
                } if domain.is_household() => format!("{e}; a task of another domain? give --domain FILE").into(),
                _ => e.into(),
            })
        }
        _ => Err("give either --task ID or --task-file FILE".into()),
    }
}

fn print_json<T: serde::Serialize>(value: &T) -> Result<(), CliError> {
    say!("{}", serde_json::to_string_pretty(value)?);
    Ok(())
}

/// Whether an error is stdout having been closed by the reader, which is no failure.
pub fn is_broken_pipe(error: &CliError) -> bool {
    error.downcast_ref::<std::io::Error>().is_some_and(|e| e.kind() == std::io::ErrorKind::BrokenPipe)
}
