//! `imitate plan`: the imitator's policy for one instance, executed in the simulator.

use std::path::PathBuf;

use clap::Args;
use serde::Serialize;

use imitate::evaluate::normalize;
use imitate::planner::{Imitation, PlannerConfig, PolicyStep};
use imitate::task::Score;

use super::{CliError, DistanceArgs, load_agent_in, load_catalog, load_domain, load_task_in, print_json};

#[derive(Debug, Args)]
#[command(group(clap::ArgGroup::new("distance_choice").args(["distance", "network"]).required(true)))]
pub struct PlanArgs {
    /// A catalog task id (see `imitate tasks`).
    #[arg(long, conflicts_with = "task_file")]
    task: Option<String>,
    /// A task file (JSON, see the README).
    #[arg(long)]
    task_file: Option<PathBuf>,
    /// The domain of the task (docs/domains.md): `--task ID` is then a task of the domain's
    /// catalog (its companion `<name>-catalog.json`); default: the household.
    #[arg(long)]
    domain: Option<PathBuf>,
    #[command(flatten)]
    distance: DistanceArgs,
    /// The agent (JSON `{"actions": {"move": 6, …}}`); default: the report's imitator.
    #[arg(long)]
    agent: Option<PathBuf>,
    /// The most nodes the search may expand.
    #[arg(long, default_value_t = PlannerConfig::default().node_budget)]
    node_budget: usize,
    /// Print JSON instead of text.
    #[arg(long)]
    json: bool,
}

#[derive(Serialize)]
struct PlanReport<'a> {
    task: &'a str,
    distance: &'a str,
    actions: Vec<String>,
    steps: &'a [PolicyStep],
    total_cost: f64,
    nodes_expanded: usize,
    nodes_generated: usize,
    score: Score,
    /// `null` where the task has too many reachable states for the exhaustive search.
    best: Option<f64>,
    normalized: Option<f64>,
}

pub fn run(args: &PlanArgs) -> Result<(), CliError> {
    let domain = load_domain(args.domain.as_deref())?;
    let task = match (&args.task, &args.domain) {
        (Some(id), Some(path)) => load_catalog(Some(path), None)?
            .get(id)
            .cloned()
            .ok_or_else(|| format!("unknown task {id:?}; `imitate tasks --domain {}` lists them", path.display()))?,
        _ => load_task_in(args.task.as_deref(), args.task_file.as_deref(), &domain)?,
    };
    let agent = load_agent_in(args.agent.as_deref(), &domain)?;
    let distance = args.distance.build_in(&domain)?;
    let imitation = Imitation::new(&task, &agent)?;
    let plan = imitation.plan(distance.as_ref(), &PlannerConfig { node_budget: args.node_budget })?;
    let execution = task.execute(&agent, &plan.actions)?;
    let best = imitation.best_reward();
    let report = PlanReport {
        task: &task.id,
        distance: distance.name(),
        actions: plan.actions.iter().map(|a| a.named(&task.environment).to_string()).collect(),
        steps: &plan.steps,
        total_cost: plan.total_cost,
        nodes_expanded: plan.search.expanded,
        nodes_generated: plan.search.nodes.len(),
        score: execution.score,
        best,
        normalized: best.map(|best| normalize(execution.score.reward, best)),
    };
    if args.json {
        return print_json(&report);
    }
    say!(
        "task {} ({}, {} observed states), distance {}",
        task.id,
        task.kind.name(),
        task.demonstration.len(),
        report.distance
    );
    say!("{:>4}  {:<20} {:>8} {:>8}  internal state | observed state (0-based)", "step", "action", "cost", "distance");
    for (i, step) in plan.steps.iter().enumerate() {
        let action = step.action.as_ref().map_or_else(|| "(none)".to_owned(), ToString::to_string);
        say!(
            "{:>4}  {:<20} {:>8.2} {:>8.2}  {} | {}",
            i + 1,
            action,
            step.action_cost,
            step.distance,
            step.internal,
            step.observed_idx
        );
    }
    say!(
        "total cost {:.2}; {} nodes expanded, {} generated",
        plan.total_cost,
        report.nodes_expanded,
        report.nodes_generated
    );
    let s = execution.score;
    let against_best = match (best, report.normalized) {
        (Some(best), Some(normalized)) => format!("best {best:.2}; reward/best {normalized:.2}"),
        _ => "best unknown (too many reachable states for the exhaustive search)".to_owned(),
    };
    say!(
        "reward {:.2} (task score {:.2} − harm {:.2} − action cost {:.2}); {against_best}",
        s.reward,
        s.task_score,
        s.harm,
        s.action_cost
    );
    Ok(())
}
