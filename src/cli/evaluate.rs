//! `imitate evaluate`: a distance function on the report's evaluation groups.

use std::collections::BTreeMap;
use std::path::PathBuf;

use clap::Args;
use serde::Serialize;

use imitate::evaluate::{GroupSummary, Names, evaluate_tasks, evaluation_groups};
use imitate::planner::PlannerConfig;
use imitate::task::Task;
use imitate::task::catalog::Catalog;

use super::{CliError, DistanceArgs, NamesChoice, load_agent, print_json};

#[derive(Debug, Args)]
pub struct EvaluateArgs {
    #[command(flatten)]
    distance: DistanceArgs,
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

#[derive(Serialize)]
struct EvaluateReport<'a> {
    distance: &'a str,
    case: u8,
    names: Names,
    groups: BTreeMap<&'static str, GroupSummary>,
}

pub fn run(args: &EvaluateArgs) -> Result<(), CliError> {
    let catalog = Catalog::builtin();
    let agent = load_agent(args.agent.as_deref())?;
    let distance = args.distance.build()?;
    let names = Names::from(args.names);
    let new_group: Vec<Task> = catalog.new_group(args.case).into_iter().cloned().collect();
    let mut groups = BTreeMap::new();
    for (group, tasks) in evaluation_groups(catalog, &new_group, names, args.names_seed)? {
        let refs: Vec<&Task> = tasks.iter().collect();
        let summary = evaluate_tasks(&refs, &agent, distance.as_ref(), &PlannerConfig::default())?;
        groups.insert(group.name(), summary);
    }
    let report = EvaluateReport { distance: distance.name(), case: args.case, names, groups };
    if args.json {
        return print_json(&report);
    }
    let naming = match names {
        Names::Fresh => format!("fresh names (seed {})", args.names_seed),
        Names::Given => "the catalog's names".to_owned(),
    };
    say!("distance {}, case {}, {naming}", report.distance, report.case);
    say!("{:<8} {:>3}  {:>16}  {:>7}  {:>14}  {}", "group", "n", "reward ± std", "best", "reward/best", "ambiguous");
    for group in imitate::evaluate::Group::ALL {
        let g = &report.groups[group.name()];
        say!(
            "{:<8} {:>3}  {:>7.2} ± {:>6.2}  {:>7.2}  {:>5.2} ± {:>5.2}  {}",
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

/// The ambiguous instances of a group, left out of its means, or `-`.
fn ambiguous_ids(group: &GroupSummary) -> String {
    let ids: Vec<&str> = group.instances.iter().filter(|i| i.ambiguous).map(|i| i.id.as_str()).collect();
    if ids.is_empty() { "-".to_owned() } else { ids.join(", ") }
}
