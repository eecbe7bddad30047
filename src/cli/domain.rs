//! `imitate domain check FILE`: a domain file checked, and what it declares summarised, so a
//! user writing one sees its faults before anything else reads it.

use std::path::PathBuf;

use clap::{Args, Subcommand};

use imitate::distance::HandCodedRules;
use imitate::domain::{Domain, HOUSEHOLD_JSON};

use super::CliError;

#[derive(Debug, Subcommand)]
pub enum DomainCommand {
    /// Check a domain file (the household's when none is given) and summarise it.
    Check(CheckArgs),
}

#[derive(Debug, Args)]
pub struct CheckArgs {
    /// The domain file (JSON, docs/domains.md); absent: the built-in household domain.
    file: Option<PathBuf>,
}

pub fn run(command: DomainCommand) -> Result<(), CliError> {
    match command {
        DomainCommand::Check(args) => check(&args),
    }
}

fn check(args: &CheckArgs) -> Result<(), CliError> {
    let (shown, text) = match &args.file {
        Some(path) => {
            let text = std::fs::read_to_string(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
            (path.display().to_string(), text)
        }
        None => ("the built-in household domain".to_owned(), HOUSEHOLD_JSON.to_owned()),
    };
    let domain = Domain::parse(&text).map_err(|e| format!("{shown}: {e}"))?;
    // The hand-coded distance's rules are the distance's to read; a file whose rules it
    // cannot read is refused here rather than at the first plan.
    HandCodedRules::of_domain(&domain).map_err(|e| format!("{shown}: {e}"))?;
    imitate::world::check_observable(&domain).map_err(|e| format!("{shown}: {e}"))?;
    let names = |list: &[usize]| list.iter().map(|&a| domain.actions[a].name.as_str()).collect::<Vec<_>>().join(", ");
    let kinds: Vec<&str> = domain.kinds.iter().filter(|k| k.observed).map(|k| k.name.as_str()).collect();
    let predicates: Vec<String> = domain
        .predicates
        .iter()
        .map(|p| format!("{}/{}{}", p.name, p.arity, if p.observed { " (observed)" } else { "" }))
        .collect();
    say!("{shown}: domain {} is valid", domain.name);
    say!("  object kinds:   {}", kinds.join(", "));
    if !domain.constants.is_empty() {
        let constants: Vec<&str> = domain.constants.iter().map(|(n, _)| n.as_str()).collect();
        say!("  constants:      {}", constants.join(", "));
    }
    say!("  predicates:     {}", predicates.join(", "));
    say!("  agent relation: {}", domain.relation_values.join(", "));
    for action in &domain.actions {
        let parameters: Vec<&str> = action.parameters.iter().map(|p| p.name.as_str()).collect();
        say!("  action {}({}) costs {}", action.name, parameters.join(", "), action.cost);
    }
    say!("  imitator:       {}", names(&domain.imitator));
    say!("  demonstrator:   {}", names(&domain.demonstrator));
    Ok(())
}
