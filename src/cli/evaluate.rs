//! `imitate evaluate`: a distance function on the report's evaluation groups and ours, or
//! (`--networks DIR`) every network of a directory on one group.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use clap::{Args, ValueEnum};
use serde::Serialize;

use imitate::distance::{DistanceFunction, HandCodedDistance};
use imitate::evaluate::{GroupSummary, Names, evaluate_tasks, evaluation_groups, generalisation_group};
use imitate::network::DistanceNetwork;
use imitate::planner::PlannerConfig;
use imitate::task::Task;
use imitate::task::catalog::{Catalog, GeneraliseKind};
use imitate::world::AgentSpec;

use super::{CliError, DistanceArgs, NamesChoice, load_agent_in, load_catalog, load_domain, load_task_in, print_json};

#[derive(Debug, Args)]
#[command(group(clap::ArgGroup::new("distance_choice").args(["distance", "network", "networks"]).required(true)))]
pub struct EvaluateArgs {
    #[command(flatten)]
    distance: DistanceArgs,
    /// Score every network (`*.json`) of this directory, or of its `networks/` (an
    /// `imitate experiment --out` directory), on `--group`: per scenario, how many networks
    /// earn at least 0.95 of the best reward, and the share of (scenario, network) pairs.
    #[arg(long, conflicts_with_all = ["distance", "network"])]
    networks: Option<PathBuf>,
    /// Evaluate the task files (`*.json`) of this directory instead of the catalog's groups,
    /// as tasks of `--domain`.
    #[arg(long, conflicts_with_all = ["networks", "group"])]
    tasks: Option<PathBuf>,
    /// The domain of `--tasks`, or whose catalog's groups to evaluate (its companion
    /// `<name>-catalog.json`, docs/domains.md); default: the household.
    #[arg(long)]
    domain: Option<PathBuf>,
    /// The catalog of `--domain`'s tasks; default: its companion `<name>-catalog.json`.
    #[arg(long, requires = "domain", conflicts_with = "tasks")]
    catalog: Option<PathBuf>,
    /// The group `--networks` scores [default: generalise].
    #[arg(long, value_enum)]
    group: Option<GroupChoice>,
    /// Which case of Tables 5.1/5.2 the `new` group tests (1 is the original's TESTING set).
    #[arg(long, default_value_t = 1, value_parser = clap::value_parser!(u8).range(1..=3))]
    case: u8,
    /// The agent (JSON); default: the report's imitator.
    #[arg(long)]
    agent: Option<PathBuf>,
    /// How the imitator's objects are named: fresh names and a shuffled order drawn from
    /// `--names-seed` (the default), or the catalog's, only to compare.
    #[arg(long, value_enum, default_value_t = NamesChoice::Fresh)]
    names: NamesChoice,
    /// The seed of the fresh names and order.
    #[arg(long, default_value_t = 1)]
    names_seed: u64,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
}

/// The groups `--networks` can score.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum GroupChoice {
    Simple,
    Complex,
    New,
    Decided,
    Generalise,
}

impl GroupChoice {
    fn group(self) -> imitate::evaluate::Group {
        use imitate::evaluate::Group;
        match self {
            GroupChoice::Simple => Group::Simple,
            GroupChoice::Complex => Group::Complex,
            GroupChoice::New => Group::New,
            GroupChoice::Decided => Group::Decided,
            GroupChoice::Generalise => Group::Generalise,
        }
    }
}

/// The share of the best reward at which a (scenario, network) pair counts as reached.
const REACHED: f64 = 0.95;

#[derive(Serialize)]
struct EvaluateReport<'a> {
    distance: &'a str,
    case: u8,
    names: Names,
    groups: BTreeMap<&'static str, GroupSummary>,
}

/// Every group `evaluate` reports, in its table's order: the report's three and the
/// experiment's decided group, then the generalisation scenarios.
const GROUPS: [imitate::evaluate::Group; 5] = {
    use imitate::evaluate::Group;
    [Group::Simple, Group::Complex, Group::New, Group::Decided, Group::Generalise]
};

/// Every group's instances, presented as `evaluate` presents them.
fn groups(
    catalog: &Catalog,
    case: u8,
    names: Names,
    names_seed: u64,
) -> Result<Vec<(imitate::evaluate::Group, Vec<Task>)>, CliError> {
    let new_group: Vec<Task> = catalog.new_group(case).into_iter().cloned().collect();
    let mut groups = evaluation_groups(catalog, &new_group, names, names_seed)?;
    groups.push((imitate::evaluate::Group::Generalise, generalisation_group(catalog, names, names_seed)?));
    Ok(groups)
}

pub fn run(args: &EvaluateArgs) -> Result<(), CliError> {
    if let Some(dir) = &args.tasks {
        return run_task_files(args, dir);
    }
    let catalog = load_catalog(args.domain.as_deref(), args.catalog.as_deref())?;
    let catalog = &catalog;
    let domain = catalog.domain();
    let agent = load_agent_in(args.agent.as_deref(), domain)?;
    let names = Names::from(args.names);
    if let Some(dir) = &args.networks {
        return run_networks(args, dir, catalog, &agent, names);
    }
    if args.group.is_some() {
        return Err(
            "--group chooses the group that --networks DIR scores; without --networks every group is evaluated".into(),
        );
    }
    let distance = args.distance.build_in(domain)?;
    let mut summaries = BTreeMap::new();
    for (group, tasks) in groups(catalog, args.case, names, args.names_seed)? {
        if tasks.is_empty() {
            // Another domain's catalog may have no decided or generalisation scenarios.
            continue;
        }
        let refs: Vec<&Task> = tasks.iter().collect();
        let summary = evaluate_tasks(&refs, &agent, distance.as_ref(), &PlannerConfig::default())?;
        summaries.insert(group.name(), summary);
    }
    let report = EvaluateReport { distance: distance.name(), case: args.case, names, groups: summaries };
    if args.json {
        return print_json(&report);
    }
    let of_domain = if domain.is_household() { String::new() } else { format!(", domain {}", domain.name) };
    say!("distance {}, case {}, {}{of_domain}", report.distance, report.case, naming(names, args.names_seed));
    say!("{:<10} {:>3}  {:>16}  {:>7}  {:>14}  {}", "group", "n", "reward ± std", "best", "reward/best", "ambiguous");
    for group in GROUPS {
        let Some(g) = report.groups.get(group.name()) else { continue };
        say!(
            "{:<10} {:>3}  {:>7.2} ± {:>6.2}  {:>7.2}  {:>5.2} ± {:>5.2}  {}",
            group.name(),
            g.n,
            g.mean,
            g.std,
            g.best,
            g.normalized_mean,
            g.normalized_std,
            ambiguous_ids(g)
        );
    }
    Ok(())
}

#[derive(Serialize)]
struct TaskFilesReport<'a> {
    distance: &'a str,
    domain: &'a str,
    names: Names,
    tasks: GroupSummary,
}

/// `evaluate --tasks DIR [--domain FILE]`: every task file of a directory, one summary.
fn run_task_files(args: &EvaluateArgs, dir: &Path) -> Result<(), CliError> {
    let domain = load_domain(args.domain.as_deref())?;
    let agent = load_agent_in(args.agent.as_deref(), &domain)?;
    let distance = args.distance.build_in(&domain)?;
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .map_err(|e| format!("cannot read {}: {e}", dir.display()))?
        .filter_map(|entry| entry.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "json"))
        .collect();
    files.sort();
    if files.is_empty() {
        return Err(format!("{}: no task files (*.json)", dir.display()).into());
    }
    let names = Names::from(args.names);
    let mut rng = <rand_chacha::ChaCha8Rng as rand::SeedableRng>::seed_from_u64(args.names_seed);
    let mut tasks = Vec::new();
    for file in &files {
        let task = load_task_in(None, Some(file), &domain)?;
        tasks.push(names.present(&task, &mut rng)?);
    }
    let refs: Vec<&Task> = tasks.iter().collect();
    let summary = evaluate_tasks(&refs, &agent, distance.as_ref(), &PlannerConfig::default())?;
    let report = TaskFilesReport { distance: distance.name(), domain: &domain.name, names, tasks: summary };
    if args.json {
        return print_json(&report);
    }
    say!(
        "distance {}, domain {}, {} tasks of {}, {}",
        report.distance,
        report.domain,
        files.len(),
        dir.display(),
        naming(names, args.names_seed)
    );
    say!("{:<40} {:>8} {:>8} {:>12}  policy", "task", "reward", "best", "reward/best");
    for i in &report.tasks.instances {
        say!("{:<40} {:>8.2} {:>8.2} {:>12.2}  {}", i.id, i.reward, i.best, i.normalized, i.actions.join(" "));
    }
    let t = &report.tasks;
    say!(
        "mean reward/best {:.2} ± {:.2} over {} tasks ({} ambiguous left out)",
        t.normalized_mean,
        t.normalized_std,
        t.n,
        t.n_ambiguous
    );
    Ok(())
}

fn naming(names: Names, seed: u64) -> String {
    match names {
        Names::Fresh => format!("fresh names (names seed {seed})"),
        Names::Given => "the catalog's names".to_owned(),
    }
}

/// The ambiguous instances of a group, left out of its means, or `-`.
fn ambiguous_ids(group: &GroupSummary) -> String {
    let ids: Vec<&str> = group.instances.iter().filter(|i| i.ambiguous).map(|i| i.id.as_str()).collect();
    if ids.is_empty() { "-".to_owned() } else { ids.join(", ") }
}

/// Pairs that reached [`REACHED`] of the best reward, of how many.
#[derive(Debug, Default, Serialize)]
struct Pairs {
    reached: usize,
    pairs: usize,
    share: f64,
}

impl Pairs {
    fn add(&mut self, reached: bool) {
        self.pairs += 1;
        self.reached += usize::from(reached);
        self.share = self.reached as f64 / self.pairs as f64;
    }
}

/// One scenario scored by every network.
#[derive(Serialize)]
struct ScenarioScores {
    id: String,
    /// The generalisation kind (`lookalike`, `context`, `one-attribute`, `relation`), for
    /// that group's scenarios.
    #[serde(skip_serializing_if = "Option::is_none")]
    kind: Option<GeneraliseKind>,
    best: f64,
    /// Left out of every count, as everywhere: no distance can decide it.
    ambiguous: bool,
    /// Hand-coded's reward/best.
    hand_coded: f64,
    /// Each network's reward/best, in the order of `networks`.
    networks: Vec<f64>,
    /// How many networks earned at least 0.95 of the best.
    reached: usize,
}

#[derive(Serialize)]
struct NetworksReport {
    group: &'static str,
    case: u8,
    names: Names,
    names_seed: u64,
    /// A pair counts when the network's reward is at least this share of the best.
    threshold: f64,
    /// The network files, relative to the directory, in the order scored.
    networks: Vec<String>,
    scenarios: Vec<ScenarioScores>,
    /// (scenario, network) pairs per generalisation kind.
    #[serde(skip_serializing_if = "BTreeMap::is_empty")]
    kinds: BTreeMap<GeneraliseKind, Pairs>,
    /// Every (scenario, network) pair of the unambiguous scenarios.
    pairs: Pairs,
    /// The scenarios on which Hand-coded reached the threshold.
    hand_coded: Pairs,
}

/// The network files of `dir`, or of `dir/networks` when that is a directory, by name.
fn network_files(dir: &Path) -> Result<Vec<PathBuf>, CliError> {
    let nested = dir.join("networks");
    let dir = if nested.is_dir() { nested } else { dir.to_path_buf() };
    let entries = std::fs::read_dir(&dir).map_err(|e| format!("cannot read {}: {e}", dir.display()))?;
    let mut files = Vec::new();
    for entry in entries {
        let path = entry.map_err(|e| format!("cannot read {}: {e}", dir.display()))?.path();
        if path.is_file() && path.extension().is_some_and(|x| x == "json") {
            files.push(path);
        }
    }
    files.sort();
    if files.is_empty() {
        return Err(format!("{} holds no network files (*.json)", dir.display()).into());
    }
    Ok(files)
}

fn run_networks(
    args: &EvaluateArgs,
    dir: &Path,
    catalog: &Catalog,
    agent: &AgentSpec,
    names: Names,
) -> Result<(), CliError> {
    let files = network_files(dir)?;
    let wanted = args.group.unwrap_or(GroupChoice::Generalise).group();
    let tasks = groups(catalog, args.case, names, args.names_seed)?
        .into_iter()
        .find(|(group, _)| *group == wanted)
        .map(|(_, tasks)| tasks)
        .unwrap_or_default();
    let refs: Vec<&Task> = tasks.iter().collect();
    let config = PlannerConfig::default();
    let hand_coded = HandCodedDistance::for_domain(catalog.domain())?;
    let hand = evaluate_tasks(&refs, agent, &hand_coded, &config)?;
    let mut scenarios: Vec<ScenarioScores> = hand
        .instances
        .iter()
        .map(|i| ScenarioScores {
            id: i.id.clone(),
            kind: GeneraliseKind::of(&i.id),
            best: i.best,
            ambiguous: i.ambiguous,
            hand_coded: i.normalized,
            networks: Vec::new(),
            reached: 0,
        })
        .collect();
    for file in &files {
        let network = DistanceNetwork::load(file).map_err(|e| format!("{}: {e}", file.display()))?;
        let summary = evaluate_tasks(&refs, agent, &network as &dyn DistanceFunction, &config)?;
        for (scenario, instance) in scenarios.iter_mut().zip(&summary.instances) {
            scenario.networks.push(instance.normalized);
            scenario.reached += usize::from(reached(instance.normalized));
        }
    }
    let mut kinds: BTreeMap<GeneraliseKind, Pairs> = BTreeMap::new();
    let (mut pairs, mut hand_coded) = (Pairs::default(), Pairs::default());
    for scenario in scenarios.iter().filter(|s| !s.ambiguous) {
        hand_coded.add(reached(scenario.hand_coded));
        for &normalized in &scenario.networks {
            pairs.add(reached(normalized));
            if let Some(kind) = scenario.kind {
                kinds.entry(kind).or_default().add(reached(normalized));
            }
        }
    }
    let base = files[0].parent().map(Path::to_path_buf).unwrap_or_default();
    let report = NetworksReport {
        group: wanted.name(),
        case: args.case,
        names,
        names_seed: args.names_seed,
        threshold: REACHED,
        networks: files.iter().map(|f| f.strip_prefix(&base).unwrap_or(f).display().to_string()).collect(),
        scenarios,
        kinds,
        pairs,
        hand_coded,
    };
    if args.json {
        return print_json(&report);
    }
    say!(
        "group {}, {} networks from {}, case {}, {}; a pair counts at reward ≥ {REACHED} × best",
        report.group,
        files.len(),
        base.display(),
        report.case,
        naming(names, args.names_seed)
    );
    say!("{:<40} {:<14} {:>7}  {:>10}  {:>9}", "scenario", "kind", "best", "hand-coded", "networks");
    for s in &report.scenarios {
        let kind = s.kind.map_or("-", GeneraliseKind::name);
        let counted = if s.ambiguous { " (ambiguous, not counted)" } else { "" };
        say!(
            "{:<40} {:<14} {:>7.2}  {:>10.2}  {:>4} of {}{counted}",
            s.id,
            kind,
            s.best,
            s.hand_coded,
            s.reached,
            files.len()
        );
    }
    for (kind, p) in &report.kinds {
        say!("{:<14} {:>4} of {:>4} pairs ({:.1} %)", kind.name(), p.reached, p.pairs, 100.0 * p.share);
    }
    let (p, h) = (&report.pairs, &report.hand_coded);
    say!("{:<14} {:>4} of {:>4} pairs ({:.1} %)", "all", p.reached, p.pairs, 100.0 * p.share);
    say!("{:<14} {:>4} of {:>4} scenarios ({:.1} %)", "hand-coded", h.reached, h.pairs, 100.0 * h.share);
    Ok(())
}

/// Whether a reward/best reaches the threshold (with room for rounding).
fn reached(normalized: f64) -> bool {
    normalized + 1e-9 >= REACHED
}
