//! `imitate domain check FILE`: a domain file checked, and what it declares summarised, so a
//! user writing one sees its faults before anything else reads it; `imitate domain import
//! FILE`: a PDDL domain description read into the domain file the service stores.

use std::path::PathBuf;

use clap::{Args, Subcommand};

use imitate::distance::HandCodedRules;
use imitate::domain::{Domain, HOUSEHOLD_JSON};

use super::{CliError, print_json, read_domain, read_file, read_pddl_description};

#[derive(Debug, Subcommand)]
pub enum DomainCommand {
    /// Check a domain file or a PDDL domain description (the household's when none is
    /// given) and summarise it.
    Check(CheckArgs),
    /// Read a PDDL domain description (docs/domains.md, *PDDL domains*) into a domain file,
    /// checked, and print it: what `POST /v1/domains` takes.
    Import(ImportArgs),
}

#[derive(Debug, Args)]
pub struct ImportArgs {
    /// The PDDL domain description (JSON naming the PDDL files).
    file: PathBuf,
}

#[derive(Debug, Args)]
pub struct CheckArgs {
    /// The domain file (JSON, docs/domains.md) or PDDL domain description (JSON naming PDDL
    /// files, docs/domains.md *PDDL domains*); absent: the built-in household domain.
    file: Option<PathBuf>,
}

pub fn run(command: DomainCommand) -> Result<(), CliError> {
    match command {
        DomainCommand::Check(args) => check(&args),
        DomainCommand::Import(args) => import(&args),
    }
}

fn import(args: &ImportArgs) -> Result<(), CliError> {
    let shown = args.file.display().to_string();
    let text = read_file(&args.file)?;
    let Some(file) = read_pddl_description(&args.file, &text)? else {
        return Err(format!("{shown}: not a PDDL domain description: it names no \"pddl\" files").into());
    };
    let domain = Domain::new(file.clone()).map_err(|e| format!("{shown} (with its PDDL files): {e}"))?;
    checked(&shown, &domain)?;
    print_json(&file)
}

/// What `domain check` and `domain import` check beyond the domain file itself.
fn checked(shown: &str, domain: &Domain) -> Result<(), CliError> {
    // The hand-coded distance's rules are the distance's to read; a file whose rules it
    // cannot read is refused here rather than at the first plan.
    HandCodedRules::of_domain(domain).map_err(|e| format!("{shown}: {e}"))?;
    imitate::world::check_observable(domain).map_err(|e| format!("{shown}: {e}"))?;
    Ok(())
}

fn check(args: &CheckArgs) -> Result<(), CliError> {
    let (shown, domain) = match &args.file {
        Some(path) => (path.display().to_string(), read_domain(path)?),
        None => {
            let domain = Domain::parse(HOUSEHOLD_JSON).map_err(|e| format!("the built-in household domain: {e}"))?;
            ("the built-in household domain".to_owned(), domain)
        }
    };
    checked(&shown, &domain)?;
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
