//! PDDL domains read into the domain model (issue 19), so that a planning researcher's
//! domain files serve as they are.
//!
//! What is read is the STRIPS subset with typing and action costs (`:strips :typing
//! :action-costs`), and the three extensions that map one for one onto a domain file's
//! conditions: `:negative-preconditions` (`not`), `:equality` (only as `(not (= ?a ?b))`,
//! a `distinct`) and `:existential-preconditions` (`exists` over literals; under `not`,
//! over one untyped atom: "nothing is held"). Everything else is refused where it is
//! written, with the construct named: other requirements, `or`, `forall`, `when`, numeric
//! fluents beyond `(increase (total-cost) N)`, durative actions, derived predicates.
//!
//! PDDL says nothing of what an observer sees, so a *PDDL domain description* (JSON,
//! [`PddlDomainFile`]) names the PDDL files and gives the rest: each object's relation to
//! the agent (the same rules as a domain file's), which predicates are observed, which
//! kinds are never seen (the floor), and which of an action's parameters are its
//! arguments as users see them (`pick(Cup)`, the spot it stands at being bound by the
//! precondition). The result is an ordinary [`DomainFile`], checked by
//! [`Domain::new`](super::Domain::new) like any other.
//!
//! **Semantics kept.** PDDL grounds every parameter over the objects of its type; a domain
//! file grounds its arguments over the observed objects of their kinds and binds every other
//! variable by the first fact that names it. So an argument may not be of a type an
//! unobserved kind belongs to (refused), a parameter that is not an argument must be named
//! by a positive precondition (refused otherwise), and the positive facts are written first,
//! then the type tests of those parameters, then the negative conditions: the conjunction
//! is the same, and nothing negative is read before its variables have values.

use std::collections::{BTreeMap, BTreeSet};

use pddl::{
    AssignOp, AtomicFormula, ConditionalEffect, FluentExpression, FunctionHead, GoalDefinition, Literal, Parser,
    PreconditionGoalDefinition, PreferenceGoalDefinition, PrimitiveEffect, Requirement, StructureDef, Term, Type,
};
use serde::{Deserialize, Serialize};

use super::file::{
    ActionFile, AgentRelationFile, ConditionFile, ConstantFile, DomainFile, EffectFile, KindFile, ParameterFile,
    PredicateFile,
};

/// The requirements read; any other is refused by name.
const READ: [Requirement; 6] = [
    Requirement::Strips,
    Requirement::Typing,
    Requirement::ActionCosts,
    Requirement::NegativePreconditions,
    Requirement::Equality,
    Requirement::ExistentialPreconditions,
];

/// How deep forms may nest: the parser recurses, and a domain of the subset read needs a
/// handful of levels.
const MAX_DEPTH: usize = 64;

/// The most types a file may declare: kinds are at most 64, and the type tree is walked
/// pairwise.
const MAX_TYPES: usize = 256;

/// A PDDL domain description: the PDDL files and what PDDL cannot say.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PddlDomainFile {
    /// The PDDL domain files, relative to this file: one, whose actions both sides have
    /// unless `imitator` and `demonstrator` say otherwise; or two, the imitator's actions
    /// first and the demonstrator's second (an action in both is written the same in both).
    pub pddl: Vec<String>,
    /// The domain's name; absent: the first PDDL file's.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub domain: Option<String>,
    /// What the domain is, for people.
    #[serde(default, skip_serializing_if = "String::is_empty")]
    pub description: String,
    /// How an observer sees each object's relation to the agent, as in a domain file.
    pub agent_relation: AgentRelationFile,
    /// The predicates whose facts between objects an observer sees (a cup IN a cupboard).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub observed: Vec<String>,
    /// The kinds (PDDL types without subtypes) whose things are never seen: those of
    /// constants such as the floor.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub unobserved: Vec<String>,
    /// For an action, the parameters that are its arguments as users see them, in the order
    /// users write them; an action not named here has all its parameters as arguments.
    #[serde(default, skip_serializing_if = "BTreeMap::is_empty")]
    pub arguments: BTreeMap<String, Vec<String>>,
    /// The imitator's actions, when they are not those of the first file.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub imitator: Option<Vec<String>>,
    /// The demonstrator's actions, when they are not those of the last file.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub demonstrator: Option<Vec<String>>,
    /// The hand-coded distance's rules, as in a domain file.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub hand_coded: Option<serde_json::Value>,
}

/// Why a PDDL domain is refused. Each message names the file and the construct.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PddlError {
    /// The text is not a PDDL domain the parser reads.
    #[error("{file}: not a PDDL domain: the parser stops at line {line}, at `{near}`")]
    Parse {
        /// The file.
        file: String,
        /// The line of the form the parser could not read.
        line: u32,
        /// The start of that form.
        near: String,
    },
    /// Parentheses that do not pair, or text after the domain.
    #[error("{file}: line {line}: {message}")]
    Syntax {
        /// The file.
        file: String,
        /// The line at fault.
        line: usize,
        /// What is wrong there.
        message: String,
    },
    /// A PDDL construct outside the subset read.
    #[error("{file}: {place}: {construct} is not supported ({hint})")]
    Unsupported {
        /// The file.
        file: String,
        /// Where it is written.
        place: String,
        /// The construct.
        construct: String,
        /// What to write instead.
        hint: String,
    },
    /// Something PDDL itself or the description gets wrong.
    #[error("{file}: {place}: {message}")]
    Invalid {
        /// The file (or the description).
        file: String,
        /// Where.
        place: String,
        /// What is wrong.
        message: String,
    },
}

impl PddlError {
    fn invalid(file: &str, place: &str, message: String) -> Self {
        Self::Invalid { file: file.to_owned(), place: place.to_owned(), message }
    }

    fn unsupported(file: &str, place: &str, construct: &str, hint: &str) -> Self {
        Self::Unsupported {
            file: file.to_owned(),
            place: place.to_owned(),
            construct: construct.to_owned(),
            hint: hint.to_owned(),
        }
    }
}

/// A PDDL domain names one file (both sides' actions) or two (the imitator's, then the
/// demonstrator's); checked before any is read.
pub fn check_file_count(description_name: &str, count: usize) -> Result<(), PddlError> {
    if (1..=2).contains(&count) {
        return Ok(());
    }
    Err(PddlError::invalid(
        description_name,
        "pddl",
        format!(
            "{count} PDDL files are named; name one (both sides' actions) or two (the imitator's, then the demonstrator's)"
        ),
    ))
}

/// One PDDL file: what users call it and its text.
#[derive(Debug, Clone, Copy)]
pub struct PddlSource<'a> {
    /// Its name in messages (the path as given).
    pub name: &'a str,
    /// Its text.
    pub text: &'a str,
}

/// Reads the PDDL files of `description` (their texts in `sources`, in its order) into a
/// domain file. `description_name` names the description in messages.
pub fn import(
    description_name: &str,
    description: &PddlDomainFile,
    sources: &[PddlSource<'_>],
) -> Result<DomainFile, PddlError> {
    let invalid = |place: &str, message: String| PddlError::invalid(description_name, place, message);
    check_file_count(description_name, sources.len())?;
    // PDDL's names are read lowercased; so are the description's names of them.
    let lower = |list: &[String]| list.iter().map(|n| n.to_lowercase()).collect::<Vec<_>>();
    let description = &PddlDomainFile {
        observed: lower(&description.observed),
        unobserved: lower(&description.unobserved),
        arguments: description.arguments.iter().map(|(k, v)| (k.to_lowercase(), v.clone())).collect(),
        imitator: description.imitator.as_deref().map(lower),
        demonstrator: description.demonstrator.as_deref().map(lower),
        ..description.clone()
    };
    let mut read = Vec::new();
    for source in sources {
        read.push(Read::new(source.name, &parse(source)?, description)?);
    }
    let first = &read[0];
    let last = &read[read.len() - 1];
    let (ours, theirs) = (&first.declarations, &last.declarations);
    for (what, differ) in [
        ("types", ours.kinds != theirs.kinds),
        ("constants", ours.constants != theirs.constants),
        ("predicates", ours.predicates != theirs.predicates),
    ] {
        if differ {
            return Err(invalid(
                "pddl",
                format!(
                    "{} and {} declare different {what}; the two sides act in one world, so declare them alike",
                    first.file, last.file
                ),
            ));
        }
    }
    for name in &description.observed {
        match first.declarations.predicates.iter().find(|(p, _)| p == name) {
            None => return Err(invalid("observed", format!("{name} is not a predicate of {}", first.file))),
            Some((_, arity)) if *arity != 2 => {
                return Err(invalid(
                    "observed",
                    format!("{name} has {arity} argument(s); an observer sees facts between two objects"),
                ));
            }
            Some(_) => {}
        }
    }
    for name in &description.unobserved {
        if !first.declarations.kinds.contains(name) {
            return Err(invalid(
                "unobserved",
                format!("{name} is not a kind of {} (a PDDL type without subtypes)", first.file),
            ));
        }
    }
    for name in description.arguments.keys() {
        if !read.iter().any(|r| r.actions.iter().any(|a| &a.name == name)) {
            return Err(invalid("arguments", format!("{name} is not an action of the PDDL files")));
        }
    }
    let mut actions: Vec<ActionFile> = Vec::new();
    for r in &read {
        for action in &r.actions {
            match actions.iter().find(|a| a.name == action.name) {
                Some(known) if known != action => {
                    return Err(invalid(
                        "pddl",
                        format!(
                            "action {} is written differently in {} and {}; an action both sides have is one action",
                            action.name, first.file, r.file
                        ),
                    ));
                }
                Some(_) => {}
                None => actions.push(action.clone()),
            }
        }
    }
    let names = |r: &Read| r.actions.iter().map(|a| a.name.clone()).collect::<Vec<_>>();
    let declarations = &first.declarations;
    Ok(DomainFile {
        domain: description.domain.clone().unwrap_or_else(|| first.name.clone()),
        description: description.description.clone(),
        kinds: declarations
            .kinds
            .iter()
            .map(|k| KindFile { name: k.clone(), observed: !description.unobserved.contains(k) })
            .collect(),
        constants: declarations
            .constants
            .iter()
            .map(|(name, kind)| ConstantFile { name: name.clone(), kind: kind.clone() })
            .collect(),
        predicates: declarations
            .predicates
            .iter()
            .map(|(name, arity)| PredicateFile {
                name: name.clone(),
                arity: *arity,
                doc: String::new(),
                observed: description.observed.contains(name),
            })
            .collect(),
        agent_relation: description.agent_relation.clone(),
        actions,
        imitator: description.imitator.clone().unwrap_or_else(|| names(first)),
        demonstrator: description.demonstrator.clone().unwrap_or_else(|| names(last)),
        hand_coded: description.hand_coded.clone(),
    })
}

/// Parses one PDDL file. PDDL is case-insensitive, so the text is read lowercased (names
/// too: a constant `Floor` is `floor` in task files). Parentheses are paired first, since
/// the parser only says which top-level form it could not read, and whatever follows the
/// domain's closing parenthesis is refused rather than left unread (a stray `)` would
/// otherwise drop every action after it).
fn parse(source: &PddlSource<'_>) -> Result<pddl::Domain, PddlError> {
    let text = source.text.to_lowercase();
    let syntax = |line: usize, message: String| PddlError::Syntax { file: source.name.to_owned(), line, message };
    let mut open = Vec::new();
    // Where the first top-level form, (define …), closed: a stray ) inside it shows there.
    let mut closed_at = None;
    for (n, line) in text.lines().enumerate() {
        let code = code(line);
        for (at, c) in code.char_indices() {
            match c {
                // A section, (:action …) or (:predicates …), opens (define …) only: one
                // opening deeper means a ) is missing in the form before it.
                '(' if code[at + 1..].trim_start().starts_with(':') && open.len() > 1 => {
                    return Err(syntax(
                        open[1],
                        format!("a ) is missing in the form opened here: line {} opens a section inside it", n + 1),
                    ));
                }
                '(' if open.len() == MAX_DEPTH => {
                    return Err(syntax(n + 1, format!("forms nest deeper than {MAX_DEPTH} here")));
                }
                '(' => open.push(n + 1),
                ')' => {
                    if open.pop().is_none() {
                        let early =
                            closed_at.map_or(String::new(), |l| format!(" (define …) already closed at line {l}:"));
                        return Err(syntax(
                            n + 1,
                            format!("this ) closes nothing;{early} a parenthesis too many before it"),
                        ));
                    }
                    if open.is_empty() {
                        closed_at.get_or_insert(n + 1);
                    }
                }
                _ => {}
            }
        }
    }
    // The innermost ( left open is where a ) is missing, near enough.
    if let Some(line) = open.last() {
        return Err(syntax(*line, "the ( opened here is never closed".into()));
    }
    let (rest, domain) = pddl::Domain::parse(text.as_str()).map_err(|e| parse_error(source.name, &e))?;
    let unread = rest.fragment().lines().enumerate().map(|(n, l)| (n, code(l).trim())).find(|(_, l)| !l.is_empty());
    if let Some((n, first)) = unread {
        return Err(syntax(
            rest.location_line() as usize + n,
            format!("`{first}` follows the end of the domain; did a parenthesis close (define …) early?"),
        ));
    }
    Ok(domain)
}

/// A line without its comment.
fn code(line: &str) -> &str {
    line.split(';').next().unwrap_or("")
}

fn parse_error(file: &str, error: &nom::Err<pddl::parsers::ParseError<'_>>) -> PddlError {
    let (line, near) = match error {
        nom::Err::Error(e) | nom::Err::Failure(e) => {
            let near: String = e.input.fragment().lines().next().unwrap_or("").trim().chars().take(60).collect();
            (e.input.location_line(), if near.is_empty() { "the end of the file".to_owned() } else { near })
        }
        nom::Err::Incomplete(_) => (0, "the end of the file".to_owned()),
    };
    PddlError::Parse { file: file.to_owned(), line, near }
}

/// What both files of a domain must declare alike.
#[derive(Debug, PartialEq)]
struct Declarations {
    /// The kinds: PDDL types without subtypes, in the order declared (`object` when the
    /// domain declares no type).
    kinds: Vec<String>,
    /// Each constant and its kind.
    constants: Vec<(String, String)>,
    /// Each predicate and its arity.
    predicates: Vec<(String, usize)>,
}

/// One PDDL file read.
struct Read {
    file: String,
    name: String,
    declarations: Declarations,
    actions: Vec<ActionFile>,
}

/// The type tree of a file.
struct Types {
    /// Every declared type's parent (`object` at the root).
    parent: BTreeMap<String, String>,
    /// The kinds: types without subtypes.
    kinds: Vec<String>,
}

impl Types {
    /// The kinds a type stands for.
    fn kinds_of(&self, name: &str) -> Option<Vec<String>> {
        if name == "object" {
            return Some(self.kinds.clone());
        }
        if !self.parent.contains_key(name) {
            return None;
        }
        Some(self.kinds.iter().filter(|k| self.descends(k, name)).cloned().collect())
    }

    fn descends(&self, kind: &str, ancestor: &str) -> bool {
        let mut at = kind.to_owned();
        // The tree was checked acyclic when built, so this walk ends at `object`.
        loop {
            if at == ancestor {
                return true;
            }
            match self.parent.get(&at) {
                Some(parent) => at = parent.clone(),
                None => return false,
            }
        }
    }
}

/// A part of a precondition, before the parts are ordered.
enum Part {
    Fact(Vec<String>),
    NotFact(Vec<String>),
    Distinct(String, String),
}

/// Whether a positive fact among `parts` names `variable`, which binds it.
fn binds(parts: &[Part], variable: &str) -> bool {
    parts.iter().any(|p| matches!(p, Part::Fact(f) if f[1..].iter().any(|a| a == variable)))
}

impl Read {
    fn new(file: &str, domain: &pddl::Domain, description: &PddlDomainFile) -> Result<Self, PddlError> {
        let unsupported =
            |place: &str, construct: &str, hint: &str| PddlError::unsupported(file, place, construct, hint);
        let invalid = |place: &str, message: String| PddlError::invalid(file, place, message);
        for requirement in domain.requirements().iter() {
            if !READ.contains(requirement) {
                return Err(unsupported(
                    ":requirements",
                    requirement.as_ref(),
                    "imitate reads :strips :typing :action-costs :negative-preconditions :equality :existential-preconditions",
                ));
            }
        }
        if !domain.extends().is_empty() {
            return Err(unsupported(":extends", ":extends", "write the domain in one file"));
        }
        if !domain.constraints().is_empty() {
            return Err(unsupported(":constraints", ":constraints", "a task's score rules say what counts"));
        }
        if !domain.timeless().is_empty() {
            return Err(unsupported(":timeless", ":timeless", "list the facts in each task's start"));
        }
        let costs = domain.requirements().contains(&Requirement::ActionCosts);
        for function in domain.functions().iter() {
            let skeleton = function.value_ref();
            if &**skeleton.symbol() as &str != "total-cost" || !skeleton.variables().is_empty() {
                return Err(unsupported(
                    &format!("function {}", &**skeleton.symbol() as &str),
                    "a numeric fluent",
                    "only (total-cost), for :action-costs",
                ));
            }
        }
        let types = types(file, domain)?;
        let mut constants = Vec::new();
        let unobserved: BTreeSet<&str> = description.unobserved.iter().map(String::as_str).collect();
        for constant in domain.constants().iter() {
            let name = constant.value().to_string();
            let place = format!("constant {name}");
            let Some(written) = single_type(constant.type_()) else {
                return Err(unsupported(&place, "a constant of (either …) types", "give it one type"));
            };
            // A kind is a type without subtypes, and a constant has one: a constant of a
            // type with subtypes would take the kind of none of them in PDDL.
            if !types.kinds.contains(&written) {
                let message = match types.kinds_of(&written) {
                    None => format!("its type {written} is not declared"),
                    Some(kinds) => format!(
                        "its type {written} has subtypes ({}); a constant is of a type without subtypes here, one of its own if need be",
                        kinds.join(", ")
                    ),
                };
                return Err(invalid(&place, message));
            }
            // Constants are never arguments and never observed: an argument ranges over a
            // task's observed objects, so a constant of an observed kind would be missed.
            if !unobserved.contains(written.as_str()) {
                return Err(invalid(
                    &place,
                    format!(
                        "it is of kind {written}, which is observed; list {written} in the description's \"unobserved\" (a constant is never an argument or seen), or make the thing an object of each task"
                    ),
                ));
            }
            constants.push((name, written));
        }
        let predicates: Vec<(String, usize)> =
            domain.predicates().iter().map(|p| (p.name().to_string(), p.variables().len())).collect();
        let mut actions = Vec::new();
        for structure in domain.structure().iter() {
            let action = match structure {
                StructureDef::Action(action) => action,
                StructureDef::DurativeAction(_) => {
                    return Err(unsupported(":durative-action", "a durative action", "actions take one step"));
                }
                StructureDef::Derived(_) => {
                    return Err(unsupported(
                        ":derived",
                        "a derived predicate",
                        "the agent relation of the description derives what an observer sees; other facts are listed",
                    ));
                }
            };
            let context = ActionContext {
                file,
                name: action.symbol().to_string(),
                types: &types,
                unobserved: &unobserved,
                arguments: description.arguments.get(&action.symbol().to_string()),
                costs,
                renamed: std::cell::Cell::new(0),
            };
            let action = context.read(action)?;
            if actions.iter().any(|a: &ActionFile| a.name == action.name) {
                return Err(invalid(&format!("action {}", action.name), "it is declared twice".into()));
            }
            actions.push(action);
        }
        Ok(Self {
            file: file.to_owned(),
            name: domain.name().to_string(),
            declarations: Declarations { kinds: types.kinds.clone(), constants, predicates },
            actions,
        })
    }
}

/// The one type of a typed name; `None` for `(either …)`.
fn single_type(t: &Type) -> Option<String> {
    match t {
        Type::Exactly(p) => Some(p.to_string()),
        Type::EitherOf(_) => None,
    }
}

fn types(file: &str, domain: &pddl::Domain) -> Result<Types, PddlError> {
    if domain.types().len() > MAX_TYPES {
        let message = format!("{} types are declared; at most {MAX_TYPES} are read", domain.types().len());
        return Err(PddlError::invalid(file, ":types", message));
    }
    let mut parents: Vec<(String, String)> = Vec::new();
    for typed in domain.types().iter() {
        let name = typed.value().to_string();
        if name == "object" {
            continue;
        }
        let place = format!("type {name}");
        let parent = single_type(typed.type_()).ok_or_else(|| {
            PddlError::unsupported(file, &place, "(either …) as a parent type", "give each type one parent")
        })?;
        if parents.iter().any(|(t, _)| *t == name) {
            return Err(PddlError::invalid(file, &place, "it is declared twice".into()));
        }
        parents.push((name, parent));
    }
    // A parent named only as a parent is a type too, under `object`.
    let implicit: Vec<String> = parents
        .iter()
        .map(|(_, p)| p.clone())
        .filter(|p| p != "object" && !parents.iter().any(|(t, _)| t == p))
        .collect::<BTreeSet<_>>()
        .into_iter()
        .collect();
    parents.extend(implicit.into_iter().map(|p| (p, "object".to_owned())));
    let parent: BTreeMap<String, String> = parents.iter().cloned().collect();
    for name in parent.keys() {
        let mut at = name;
        for _ in 0..=parent.len() {
            match parent.get(at) {
                Some(up) => at = up,
                None => break,
            }
        }
        if at != "object" {
            return Err(PddlError::invalid(file, &format!("type {name}"), "its parents form a cycle".into()));
        }
    }
    let inner: BTreeSet<&String> = parent.values().collect();
    // In the order declared, which is the order of the domain file's kinds.
    let mut kinds: Vec<String> = parents.iter().filter(|(t, _)| !inner.contains(t)).map(|(t, _)| t.clone()).collect();
    if kinds.is_empty() {
        kinds.push("object".into());
    }
    Ok(Types { parent, kinds })
}

/// The variables in scope: each as written, and as the domain file names it (a variable of
/// `exists` gets a name of its own, so that it neither captures nor leaks).
type Scope = Vec<(String, String)>;

/// What reading one action needs.
struct ActionContext<'a> {
    file: &'a str,
    name: String,
    types: &'a Types,
    unobserved: &'a BTreeSet<&'a str>,
    arguments: Option<&'a Vec<String>>,
    costs: bool,
    /// How many `exists` variables have been renamed.
    renamed: std::cell::Cell<usize>,
}

impl ActionContext<'_> {
    fn place(&self) -> String {
        format!("action {}", self.name)
    }

    fn unsupported(&self, construct: &str, hint: &str) -> PddlError {
        PddlError::unsupported(self.file, &self.place(), construct, hint)
    }

    fn forall_refused(&self) -> PddlError {
        self.unsupported(
            "forall in a precondition (:universal-preconditions)",
            "for \"nothing is held\" write (not (exists (?x) (held ?x)))",
        )
    }

    fn invalid(&self, message: String) -> PddlError {
        PddlError::invalid(self.file, &self.place(), message)
    }

    /// The kinds a typed variable's type stands for.
    fn kinds(&self, variable: &str, t: &Type) -> Result<Vec<String>, PddlError> {
        let mut kinds = BTreeSet::new();
        let primitive: Vec<String> = match t {
            Type::Exactly(p) => vec![p.to_string()],
            Type::EitherOf(list) => list.iter().map(|p| p.to_string()).collect(),
        };
        for name in primitive {
            let of = self
                .types
                .kinds_of(&name)
                .ok_or_else(|| self.invalid(format!("{variable} is of type {name}, which is not declared")))?;
            kinds.extend(of);
        }
        // In the domain's kind order.
        Ok(self.types.kinds.iter().filter(|k| kinds.contains(*k)).cloned().collect())
    }

    /// The conditions that keep a variable bound by a fact to the kinds of its type.
    fn type_tests(&self, variable: &str, kinds: &[String]) -> Vec<ConditionFile> {
        if kinds.len() == self.types.kinds.len() {
            return Vec::new();
        }
        if let [kind] = kinds {
            return vec![ConditionFile::Kind([variable.to_owned(), kind.clone()])];
        }
        self.types
            .kinds
            .iter()
            .filter(|k| !kinds.contains(*k))
            .map(|k| ConditionFile::Not(Box::new(ConditionFile::Kind([variable.to_owned(), k.clone()]))))
            .collect()
    }

    fn read(&self, action: &pddl::ActionDefinition) -> Result<ActionFile, PddlError> {
        let mut parameters: Vec<(String, Vec<String>)> = Vec::new();
        for typed in action.parameters().iter() {
            let variable = typed.value().to_string();
            if parameters.iter().any(|(v, _)| *v == variable) {
                return Err(self.invalid(format!("parameter {variable} is listed twice")));
            }
            let kinds = self.kinds(&variable, typed.type_())?;
            parameters.push((variable, kinds));
        }
        // The description's arguments, as variables (`?` optional, case as PDDL's: none).
        let arguments: Option<Vec<String>> = self
            .arguments
            .map(|list| list.iter().map(|a| format!("?{}", a.trim_start_matches('?').to_lowercase())).collect());
        if let Some(list) = &arguments {
            for (k, a) in list.iter().enumerate() {
                if !parameters.iter().any(|(v, _)| v == a) {
                    return Err(
                        self.invalid(format!("the description names {a} as an argument, which is not a parameter"))
                    );
                }
                if list[..k].contains(a) {
                    return Err(self.invalid(format!("the description names {a} as an argument twice")));
                }
            }
        }
        let is_argument = |variable: &str| arguments.as_ref().is_none_or(|list| list.iter().any(|a| a == variable));
        // Arguments in the description's order, which is how users write the action.
        let ordered: Vec<&(String, Vec<String>)> = match &arguments {
            None => parameters.iter().collect(),
            Some(list) => list.iter().filter_map(|a| parameters.iter().find(|(v, _)| v == a)).collect(),
        };
        let observed: Vec<&String> =
            self.types.kinds.iter().filter(|k| !self.unobserved.contains(k.as_str())).collect();
        let mut shown = Vec::new();
        for (variable, kinds) in ordered {
            if let Some(hidden) = kinds.iter().find(|k| self.unobserved.contains(k.as_str())) {
                return Err(self.invalid(format!(
                    "argument {variable} can stand for a thing of kind {hidden}, which is never observed; \
                     name the action's other arguments in the description's \"arguments\", so that a precondition binds {variable}, \
                     or give it a type without {hidden}"
                )));
            }
            let kinds = if kinds.len() == observed.len() { Vec::new() } else { kinds.clone() };
            shown.push(ParameterFile { name: variable.clone(), kinds });
        }

        let mut scope: Scope = parameters.iter().map(|(v, _)| (v.clone(), v.clone())).collect();
        let mut literals = Vec::new();
        let mut exists_tests = Vec::new();
        for precondition in action.precondition().iter() {
            match precondition {
                PreconditionGoalDefinition::Preference(PreferenceGoalDefinition::Goal(goal)) => {
                    self.goal(goal, &mut scope, &mut literals, &mut exists_tests)?;
                }
                PreconditionGoalDefinition::Preference(PreferenceGoalDefinition::Preference(_)) => {
                    return Err(self.unsupported("a preference (:preferences)", "a precondition holds or not"));
                }
                PreconditionGoalDefinition::Forall(..) => {
                    return Err(self.forall_refused());
                }
            }
        }
        let mut require = Vec::new();
        for literal in &literals {
            if let Part::Fact(fact) = literal {
                require.push(ConditionFile::Fact(fact.clone()));
            }
        }
        for (variable, kinds) in parameters.iter().filter(|(v, _)| !is_argument(v)) {
            if !binds(&literals, variable) {
                return Err(self.invalid(format!(
                    "parameter {variable} is not an argument, so a positive precondition must name it (as (at ?item {variable}) would)"
                )));
            }
            require.extend(self.type_tests(variable, kinds));
        }
        require.extend(exists_tests);
        for literal in literals {
            match literal {
                Part::Fact(_) => {}
                Part::NotFact(fact) => require.push(ConditionFile::Not(Box::new(ConditionFile::Fact(fact)))),
                Part::Distinct(a, b) => require.push(ConditionFile::Distinct([a, b])),
            }
        }

        // Effects name parameters only: every exists has taken its variables out of
        // `scope` again, so the parameters are what is left.
        let (effects, cost) = self.effects(action, &scope)?;
        Ok(ActionFile { name: self.name.clone(), parameters: shown, cost, require, effects })
    }

    /// The effects and the cost of an action whose parameters are `parameters`.
    fn effects(
        &self,
        action: &pddl::ActionDefinition,
        parameters: &Scope,
    ) -> Result<(Vec<EffectFile>, f64), PddlError> {
        let mut effects = Vec::new();
        let mut cost = None::<f64>;
        for effect in action.effect().iter().flat_map(|e| e.iter()) {
            let primitive = match effect {
                ConditionalEffect::Effect(p) => p,
                ConditionalEffect::Forall(_) => {
                    return Err(
                        self.unsupported("forall in an effect", "name each changed fact through the parameters")
                    );
                }
                ConditionalEffect::When(_) => {
                    return Err(self.unsupported("when (:conditional-effects)", "write one action per case"));
                }
            };
            match primitive {
                PrimitiveEffect::AtomicFormula(atom) => {
                    effects.push(EffectFile::Add(self.effect_fact(atom, parameters)?))
                }
                PrimitiveEffect::NotAtomicFormula(atom) => {
                    effects.push(EffectFile::Delete(self.effect_fact(atom, parameters)?))
                }
                PrimitiveEffect::AssignNumericFluent(AssignOp::Increase, head, FluentExpression::Number(n))
                    if total_cost(head) =>
                {
                    // f32 in the parser: read back through its shortest decimal, so 0.1 stays 0.1.
                    let n: f64 = f32::to_string(n).parse().unwrap_or(f64::NAN);
                    *cost.get_or_insert(0.0) += n;
                }
                PrimitiveEffect::AssignNumericFluent(..) => {
                    return Err(self.unsupported(
                        "a numeric effect (:numeric-fluents)",
                        "only (increase (total-cost) N) with a number N",
                    ));
                }
                PrimitiveEffect::AssignObjectFluent(..) => {
                    return Err(self.unsupported(
                        "an object fluent (:object-fluents), or a misspelt effect",
                        "an effect is (p …), (not (p …)) or (increase (total-cost) N)",
                    ));
                }
            }
        }
        // PDDL applies deletions first, so a fact the action both adds and deletes holds
        // after it; a domain file refuses such a pair, so the deletion goes.
        let added: Vec<Vec<String>> =
            effects.iter().filter_map(|e| if let EffectFile::Add(f) = e { Some(f.clone()) } else { None }).collect();
        effects.retain(|e| !matches!(e, EffectFile::Delete(f) if added.contains(f)));
        // Without :action-costs every action costs one step, as a PDDL planner counts; with
        // it, an action that increases nothing costs nothing.
        let cost = cost.unwrap_or(if self.costs { 0.0 } else { 1.0 });
        Ok((effects, cost))
    }

    fn goal(
        &self,
        goal: &GoalDefinition,
        scope: &mut Scope,
        literals: &mut Vec<Part>,
        exists_tests: &mut Vec<ConditionFile>,
    ) -> Result<(), PddlError> {
        match goal {
            GoalDefinition::AtomicFormula(atom) | GoalDefinition::Literal(Literal::AtomicFormula(atom)) => {
                literals.push(self.positive(atom, scope)?);
            }
            GoalDefinition::Literal(Literal::NotAtomicFormula(atom)) => literals.push(self.negative(atom, scope)?),
            GoalDefinition::And(list) => {
                for g in list {
                    self.goal(g, scope, literals, exists_tests)?;
                }
            }
            GoalDefinition::Not(inner) => match &**inner {
                GoalDefinition::AtomicFormula(atom) | GoalDefinition::Literal(Literal::AtomicFormula(atom)) => {
                    literals.push(self.negative(atom, scope)?);
                }
                GoalDefinition::Exists(variables, body) => literals.push(self.not_exists(variables, body, scope)?),
                _ => {
                    return Err(self.unsupported(
                        "not of anything but an atom, an equality or exists over one atom",
                        "push the not inward, or split the action",
                    ));
                }
            },
            GoalDefinition::Exists(variables, body) => {
                let outer = scope.len();
                let mut added = Vec::new();
                for typed in variables.iter() {
                    let written = typed.value().to_string();
                    let kinds = self.kinds(&written, typed.type_())?;
                    let ours = self.fresh(&written);
                    scope.push((written.clone(), ours.clone()));
                    added.push((written, ours, kinds));
                }
                let before = literals.len();
                self.goal(body, scope, literals, exists_tests)?;
                // What exists binds is seen inside it only.
                scope.truncate(outer);
                for (written, ours, kinds) in added {
                    if !binds(&literals[before..], &ours) {
                        return Err(
                            self.invalid(format!("exists binds {written}, which no positive atom inside names"))
                        );
                    }
                    exists_tests.extend(self.type_tests(&ours, &kinds));
                }
            }
            GoalDefinition::Or(_) => {
                return Err(self.unsupported("or (:disjunctive-preconditions)", "write one action per alternative"));
            }
            GoalDefinition::Imply(..) => {
                return Err(self.unsupported("imply (:disjunctive-preconditions)", "write one action per case"));
            }
            GoalDefinition::ForAll(..) => {
                return Err(self.forall_refused());
            }
            GoalDefinition::FluentComparison(_) => {
                return Err(self.unsupported("a numeric comparison (:numeric-fluents)", "conditions are facts"));
            }
        }
        Ok(())
    }

    /// `(not (exists (?v …) atom))`: the atom's absence for every value of its own variables,
    /// which a domain file says as `not` of a fact whose variables nothing bound before.
    fn not_exists(
        &self,
        variables: &pddl::TypedVariables,
        body: &GoalDefinition,
        scope: &Scope,
    ) -> Result<Part, PddlError> {
        let mut inner_scope = scope.clone();
        for typed in variables.iter() {
            let written = typed.value().to_string();
            if self.kinds(&written, typed.type_())?.len() != self.types.kinds.len() {
                return Err(self.unsupported(
                    "a typed variable in (not (exists …))",
                    "leave it untyped: the atom it is in says what it can be",
                ));
            }
            let ours = self.fresh(&written);
            inner_scope.push((written, ours));
        }
        let (GoalDefinition::AtomicFormula(atom) | GoalDefinition::Literal(Literal::AtomicFormula(atom))) = body else {
            return Err(self.unsupported(
                "(not (exists …)) over anything but one atom",
                "write (not (exists (?x) (held ?x))), one atom",
            ));
        };
        match self.positive(atom, &inner_scope)? {
            Part::Fact(fact) => Ok(Part::NotFact(fact)),
            _ => Err(self.unsupported("an equality under exists", "compare parameters")),
        }
    }

    /// The domain file's name for a variable of `exists`: its own, since a domain file's
    /// variables have one scope per action.
    fn fresh(&self, written: &str) -> String {
        let n = self.renamed.get() + 1;
        self.renamed.set(n);
        format!("{written}~{n}")
    }

    fn positive(&self, atom: &AtomicFormula<Term>, scope: &[(String, String)]) -> Result<Part, PddlError> {
        match atom {
            AtomicFormula::Predicate(p) => Ok(Part::Fact(self.fact(p.predicate(), p.values(), scope)?)),
            AtomicFormula::Equality(_) => {
                Err(self
                    .unsupported("(= a b) that must hold", "use the same variable twice; only (not (= ?a ?b)) is read"))
            }
        }
    }

    fn negative(&self, atom: &AtomicFormula<Term>, scope: &[(String, String)]) -> Result<Part, PddlError> {
        match atom {
            AtomicFormula::Predicate(p) => Ok(Part::NotFact(self.fact(p.predicate(), p.values(), scope)?)),
            AtomicFormula::Equality(e) => {
                Ok(Part::Distinct(self.term(e.first(), scope)?, self.term(e.second(), scope)?))
            }
        }
    }

    fn effect_fact(
        &self,
        atom: &AtomicFormula<Term>,
        parameters: &[(String, String)],
    ) -> Result<Vec<String>, PddlError> {
        match atom {
            AtomicFormula::Predicate(p) => self.fact(p.predicate(), p.values(), parameters),
            AtomicFormula::Equality(_) => Err(self.invalid("an equality is not an effect".into())),
        }
    }

    fn fact(
        &self,
        predicate: &pddl::Predicate,
        values: &[Term],
        scope: &[(String, String)],
    ) -> Result<Vec<String>, PddlError> {
        let mut fact = vec![predicate.to_string()];
        for value in values {
            fact.push(self.term(value, scope)?);
        }
        Ok(fact)
    }

    fn term(&self, term: &Term, scope: &[(String, String)]) -> Result<String, PddlError> {
        match term {
            // A constant; the domain checker refuses one that is not declared.
            Term::Name(name) => Ok(name.to_string()),
            Term::Variable(v) => {
                let variable = v.to_string();
                // The innermost binding: an exists may reuse a name.
                match scope.iter().rev().find(|(written, _)| *written == variable) {
                    Some((_, ours)) => Ok(ours.clone()),
                    None => Err(self.invalid(format!(
                        "{variable} is not a parameter here, nor bound by an enclosing exists (effects see parameters only)"
                    ))),
                }
            }
            Term::Function(_) => Err(self.unsupported(
                "a (…) where an argument stands: a function term (:object-fluents), or a misspelt not",
                "an argument is a ?variable or a constant",
            )),
        }
    }
}

fn total_cost(head: &FunctionHead) -> bool {
    match head {
        FunctionHead::Simple(symbol) => &**symbol as &str == "total-cost",
        FunctionHead::WithTerms(symbol, terms) => &**symbol as &str == "total-cost" && terms.is_empty(),
    }
}

#[cfg(test)]
#[expect(clippy::float_cmp, reason = "the costs compared are written in the text, exact in f64")]
mod tests {
    use super::*;
    use crate::domain::Domain;

    /// A classic blocks world (the robot's four operators), `handempty` a fact of arity 0.
    const BLOCKS: &str = "
        (define (domain blocks)
          (:requirements :strips :typing)
          (:types block)
          (:predicates (on ?x - block ?y - block) (ontable ?x - block) (clear ?x - block)
                       (handempty) (holding ?x - block))
          (:action pick-up :parameters (?x - block)
             :precondition (and (clear ?x) (ontable ?x) (handempty))
             :effect (and (not (ontable ?x)) (not (clear ?x)) (not (handempty)) (holding ?x)))
          (:action put-down :parameters (?x - block)
             :precondition (holding ?x)
             :effect (and (not (holding ?x)) (clear ?x) (handempty) (ontable ?x)))
          (:action stack :parameters (?x - block ?y - block)
             :precondition (and (holding ?x) (clear ?y) (not (= ?x ?y)))
             :effect (and (not (holding ?x)) (not (clear ?y)) (clear ?x) (handempty) (on ?x ?y)))
          (:action unstack :parameters (?x - block ?y - block)
             :precondition (and (on ?x ?y) (clear ?x) (handempty))
             :effect (and (holding ?x) (clear ?y) (not (clear ?x)) (not (handempty)) (not (on ?x ?y)))))";

    fn description() -> PddlDomainFile {
        serde_json::from_value(serde_json::json!({
            "pddl": ["blocks.pddl"],
            "observed": ["on"],
            "agent_relation": {"values": ["NEXT", "AWAY", "HELD"], "rules": [
                {"value": "HELD", "when": [{"fact": ["holding", "?object"]}]},
                {"value": "NEXT", "when": [{"fact": ["clear", "?object"]}]},
                {"value": "AWAY"}
            ]}
        }))
        .expect("a description")
    }

    fn read(description: &PddlDomainFile, texts: &[&str]) -> Result<DomainFile, PddlError> {
        let names: Vec<String> = (0..texts.len()).map(|i| format!("file{i}.pddl")).collect();
        let sources: Vec<PddlSource<'_>> =
            texts.iter().zip(&names).map(|(text, name)| PddlSource { name, text }).collect();
        import("blocks.json", description, &sources)
    }

    fn refused(texts: &[&str], expected: &str) {
        match read(&description(), texts) {
            Ok(file) => panic!("accepted: {file:?}"),
            Err(e) => assert!(e.to_string().contains(expected), "expected {expected:?} in {e}"),
        }
    }

    #[test]
    fn a_strips_blocks_world_is_a_domain_with_one_kind_a_fact_of_arity_zero_and_unit_costs() {
        let file = read(&description(), &[BLOCKS]).expect("read");
        assert_eq!(file.domain, "blocks");
        assert_eq!(file.kinds.iter().map(|k| k.name.as_str()).collect::<Vec<_>>(), ["block"]);
        let handempty = file.predicates.iter().find(|p| p.name == "handempty").expect("handempty");
        assert_eq!(handempty.arity, 0);
        assert!(file.predicates.iter().find(|p| p.name == "on").is_some_and(|p| p.observed));
        // Without :action-costs a plan is counted in steps, as a PDDL planner counts it.
        assert!(file.actions.iter().all(|a| a.cost == 1.0));
        // One file: both sides have its actions.
        assert_eq!(file.imitator, file.demonstrator);
        let stack = &file.actions[2];
        assert_eq!(stack.require.last(), Some(&ConditionFile::Distinct(["?x".into(), "?y".into()])));
        let domain = Domain::new(file).expect("a valid domain");
        assert_eq!(domain.actions.len(), 4);
    }

    #[test]
    fn costs_are_summed_and_an_action_without_one_costs_nothing_under_action_costs() {
        let text = BLOCKS
            .replace(":requirements :strips :typing", ":requirements :strips :typing :action-costs")
            .replace("(:action pick-up", "(:functions (total-cost) - number) (:action pick-up")
            .replace(
                "(holding ?x)))\n          (:action put-down",
                "(holding ?x) (increase (total-cost) 2.5)))\n          (:action put-down",
            );
        let file = read(&description(), &[&text]).expect("read");
        assert_eq!(file.actions[0].cost, 2.5);
        assert_eq!(file.actions[1].cost, 0.0);
    }

    #[test]
    fn a_parameter_that_is_not_an_argument_is_bound_by_a_positive_fact_before_anything_negative() {
        let mut d = description();
        d.arguments.insert("unstack".into(), vec!["?x".into()]);
        let file = read(&d, &[BLOCKS]).expect("read");
        let unstack = &file.actions[3];
        assert_eq!(unstack.parameters.len(), 1);
        // The facts first, in the order written; nothing negative here.
        assert_eq!(unstack.require[0], ConditionFile::Fact(vec!["on".into(), "?x".into(), "?y".into()]));
        Domain::new(file).expect("valid");
        // A hidden parameter that only a negative condition names would change meaning.
        d.arguments.insert("stack".into(), vec!["?x".into()]);
        let text =
            BLOCKS.replace("(and (holding ?x) (clear ?y) (not (= ?x ?y)))", "(and (holding ?x) (not (clear ?y)))");
        let e = read(&d, &[&text]).expect_err("refused");
        assert!(
            e.to_string().contains("parameter ?y is not an argument, so a positive precondition must name it"),
            "{e}"
        );
    }

    #[test]
    fn typed_hidden_parameters_and_exists_keep_their_types() {
        let text = "
            (define (domain shop)
              (:requirements :strips :typing :existential-preconditions :negative-preconditions)
              (:types cup plate - item item shelf - object)
              (:predicates (at ?a ?b) (held ?a))
              (:action take :parameters (?i - item ?s - shelf)
                 :precondition (and (at ?i ?s) (not (exists (?x) (held ?x))))
                 :effect (and (held ?i) (not (at ?i ?s))))
              (:action look :parameters (?s - shelf)
                 :precondition (exists (?c - cup) (at ?c ?s))
                 :effect (and)))";
        let mut d = description();
        d.agent_relation = serde_json::from_value(serde_json::json!(
            {"values": ["HELD", "AWAY"], "rules": [{"value": "HELD", "when": [{"fact": ["held", "?object"]}]}, {"value": "AWAY"}]}
        ))
        .expect("rules");
        d.observed.clear();
        d.arguments.insert("take".into(), vec!["?i".into()]);
        let file = read(&d, &[text]).expect("read");
        assert_eq!(file.kinds.iter().map(|k| k.name.as_str()).collect::<Vec<_>>(), ["cup", "plate", "shelf"]);
        let take = &file.actions[0];
        assert_eq!(take.parameters, [ParameterFile { name: "?i".into(), kinds: vec!["cup".into(), "plate".into()] }]);
        assert_eq!(take.require[1], ConditionFile::Kind(["?s".into(), "shelf".into()]));
        assert_eq!(
            take.require[2],
            ConditionFile::Not(Box::new(ConditionFile::Fact(vec!["held".into(), "?x~1".into()])))
        );
        assert_eq!(file.actions[1].require[1], ConditionFile::Kind(["?c~1".into(), "cup".into()]));
        Domain::new(file).expect("valid");
        // Under not, a typed variable would need a test inside the not: refused, not dropped.
        let typed = text.replace("(exists (?x) (held ?x))", "(exists (?x - cup) (held ?x))");
        let e = read(&d, &[&typed]).expect_err("refused");
        assert!(e.to_string().contains("a typed variable in (not (exists …)) is not supported"), "{e}");
    }

    #[test]
    fn an_exists_variable_neither_captures_an_earlier_one_nor_outlives_its_exists() {
        // "Nothing is held and something is clear": the two ?x are two variables.
        let text = BLOCKS.replacen(
            "(and (clear ?x) (ontable ?x) (handempty))",
            "(and (clear ?x) (ontable ?x) (not (exists (?y) (holding ?y))) (exists (?y) (clear ?y)))",
            1,
        );
        let file = read(&description(), &[&text]).expect("read");
        let require = &file.actions[0].require;
        assert!(require.contains(&ConditionFile::Fact(vec!["clear".into(), "?y~2".into()])), "{require:?}");
        assert!(
            require.contains(&ConditionFile::Not(Box::new(ConditionFile::Fact(vec!["holding".into(), "?y~1".into()])))),
            "{require:?}"
        );
        // After its exists, ?y is free again: PDDL refuses it, and so do we.
        let leak = BLOCKS.replacen(
            "(and (clear ?x) (ontable ?x) (handempty))",
            "(and (clear ?x) (exists (?y) (on ?x ?y)) (holding ?y))",
            1,
        );
        refused(&[&leak], "?y is not a parameter here");
    }

    #[test]
    fn a_constant_is_of_a_kind_without_subtypes_that_is_never_observed() {
        let table = |t: &str| {
            BLOCKS.replace("(:types block)", &format!("(:types block - thing thing) (:constants table - {t})"))
        };
        refused(&[&table("thing")], "constant table: its type thing has subtypes (block)");
        refused(&[&table("block")], "constant table: it is of kind block, which is observed");
        let mut d = description();
        d.unobserved.push("spot".into());
        let text = BLOCKS.replace("(:types block)", "(:types block spot) (:constants table - spot)");
        let file = read(&d, &[&text]).expect("read");
        assert_eq!(file.constants, [ConstantFile { name: "table".into(), kind: "spot".into() }]);
    }

    #[test]
    fn a_fact_added_and_deleted_holds_after_the_action_as_in_pddl() {
        let text = BLOCKS.replacen("(holding ?x)))\n", "(holding ?x) (not (holding ?x))))\n", 1);
        let file = read(&description(), &[&text]).expect("read");
        let effects = &file.actions[0].effects;
        assert!(effects.contains(&EffectFile::Add(vec!["holding".into(), "?x".into()])), "{effects:?}");
        assert!(!effects.contains(&EffectFile::Delete(vec!["holding".into(), "?x".into()])), "{effects:?}");
        Domain::new(file).expect("valid");
    }

    #[test]
    fn deep_nesting_and_huge_type_trees_are_refused_before_the_parser_recurses() {
        let deep = BLOCKS.replacen(
            "(and (clear ?x) (ontable ?x) (handempty))",
            &format!("{}(clear ?x){}", "(and ".repeat(10_000), ")".repeat(10_000)),
            1,
        );
        refused(&[&deep], "forms nest deeper than 64 here");
        let types: String = (0..4_000).map(|i| format!("t{i} - t{} ", i + 1)).collect();
        refused(&[&BLOCKS.replace("(:types block)", &format!("(:types block {types})"))], "at most 256 are read");
    }

    #[test]
    fn constructs_outside_the_subset_are_refused_by_name() {
        let with = |from: &str, to: &str| {
            assert!(BLOCKS.contains(from), "{from}");
            BLOCKS.replacen(from, to, 1)
        };
        refused(
            &[&with("(holding ?x)))\n", "(when (clear ?x) (holding ?x))))\n")],
            "when (:conditional-effects) is not supported",
        );
        refused(
            &[&with("(and (clear ?x) (ontable ?x)", "(and (clear ?x) (forall (?y) (clear ?y))")],
            "forall in a precondition",
        );
        refused(&[&with(":typing)", ":typing :adl)")], ":requirements: :adl is not supported");
        refused(&[&with("(and (clear ?x) (ontable ?x)", "(and (clear ?x) (= ?x ?x)")], "(= a b) that must hold");
        refused(
            &[&with("(:action pick-up", "(:functions (fuel) - number) (:action pick-up")],
            "function fuel: a numeric fluent",
        );
        refused(
            &[&with("(clear ?x) (ontable ?x)", "(clear ?x) (ontable ?z)")],
            "?z is not a parameter here, nor bound by an enclosing exists",
        );
        refused(&[&with("(holding ?x)))\n", "(holding ?z)))\n")], "?z is not a parameter here");
        refused(&[BLOCKS, &with("(not (= ?x ?y))", "(clear ?x)")], "action stack is written differently");
        refused(&[BLOCKS, &with("(handempty)", "(empty)")], "declare different predicates");
        refused(&[BLOCKS, BLOCKS, BLOCKS], "3 PDDL files are named");
        refused(
            &[&with("(:types block)", "(:types block disk) (:constants table - object)")],
            "constant table: its type object",
        );
    }

    #[test]
    fn pddl_is_read_case_insensitively_and_nothing_after_the_domain_is_left_unread() {
        let upper = BLOCKS
            .replace("(define", "(DEFINE")
            .replace("(:action stack", "(:ACTION STACK")
            .replace("(and (holding ?x) (clear ?y)", "(AND (HOLDING ?X) (CLEAR ?Y)");
        let mut d = description();
        d.arguments.insert("Stack".into(), vec!["?Y".into(), "x".into()]);
        let file = read(&d, &[&upper]).expect("read");
        // The description's order is the arguments' order: stack(?y, ?x).
        let names: Vec<&str> = file.actions[2].parameters.iter().map(|p| p.name.as_str()).collect();
        assert_eq!(names, ["?y", "?x"]);
        for (text, expected) in [
            (
                BLOCKS.replacen("(ontable ?x) (handempty))", "(ontable ?x) (handempty)))", 1),
                "line 18: this ) closes nothing; (define …) already closed at line 9",
            ),
            (
                BLOCKS.replacen("(:action pick-up", "((:action pick-up", 1),
                "line 7: a ) is missing in the form opened here",
            ),
            (format!("{BLOCKS}\n (:action fly"), "line 19: the ( opened here is never closed"),
            (format!("{BLOCKS}\n ; a comment is fine\n"), ""),
            (format!("{BLOCKS}\n (:action fly)"), "`(:action fly)` follows the end of the domain"),
        ] {
            assert_ne!(text, BLOCKS, "the change applies");
            match read(&description(), &[&text]) {
                Ok(_) => assert!(expected.is_empty(), "accepted, expected {expected:?}"),
                Err(e) => assert!(!expected.is_empty() && e.to_string().contains(expected), "{expected:?}: {e}"),
            }
        }
        refused(&[&BLOCKS.replace("(:action put-down", "(:action pick-up")], "action pick-up: it is declared twice");
    }

    #[test]
    fn the_description_names_only_what_the_pddl_declares() {
        for (change, expected) in [
            (serde_json::json!({"observed": ["under"]}), "observed: under is not a predicate"),
            (serde_json::json!({"unobserved": ["table"]}), "unobserved: table is not a kind"),
            (serde_json::json!({"arguments": {"fly": ["?x"]}}), "arguments: fly is not an action"),
            (serde_json::json!({"arguments": {"stack": ["?z"]}}), "names ?z as an argument, which is not a parameter"),
            (serde_json::json!({"arguments": {"stack": ["?x", "x"]}}), "names ?x as an argument twice"),
            (serde_json::json!({"observed": ["clear"]}), "observed: clear has 1 argument(s)"),
        ] {
            let mut d = serde_json::to_value(description()).expect("json");
            for (key, value) in change.as_object().expect("an object") {
                d[key] = value.clone();
            }
            let d: PddlDomainFile = serde_json::from_value(d).expect("a description");
            let e = read(&d, &[BLOCKS]).expect_err("refused");
            assert!(e.to_string().contains(expected), "expected {expected:?} in {e}");
        }
    }
}
