//! A domain file checked and compiled: names resolved to indices, variables to slots, and
//! every fault that can be seen without a world refused with a message that names it.

use std::collections::BTreeSet;

use super::file::{ActionFile, ConditionFile, DomainFile, EffectFile, RuleFile};

/// The most arguments a predicate may have: states are bit sets over every grounding, so a
/// predicate of arity k over N things takes N^k bits. A predicate of arity 0 (PDDL's
/// `(handempty)`) is one bit.
pub const MAX_ARITY: usize = 2;

/// The most parameters an action may have: a grounded action is kept, small and `Copy`, in
/// every node of a search.
pub const MAX_PARAMETERS: usize = 4;

/// The most relation values, kinds and constants a domain may declare (values are kept in a
/// byte; constants widen every state's bit set quadratically).
pub const MAX_VALUES: usize = 64;

/// Why a domain file is refused. Each message names the part at fault.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DomainError {
    /// The JSON does not have the domain file's shape.
    #[error("not a domain file: {0}")]
    Parse(String),
    /// A name is empty, or used twice among kinds, constants, predicates, actions or
    /// relation values.
    #[error("{what} {name:?} is declared twice (or is empty)")]
    Duplicate {
        /// What kind of name.
        what: &'static str,
        /// The name.
        name: String,
    },
    /// A kind, predicate, constant, relation value or action is used but not declared.
    #[error("{place}: {what} {name:?} is not declared")]
    Undeclared {
        /// Where it is used.
        place: String,
        /// What kind of name.
        what: &'static str,
        /// The name.
        name: String,
    },
    /// A fact has the wrong number of arguments, or a predicate an arity out of range.
    #[error("{place}: {predicate} takes {expected} argument(s), not {given}")]
    Arity {
        /// Where.
        place: String,
        /// The predicate.
        predicate: String,
        /// Its arity (for a declaration: the largest allowed).
        expected: usize,
        /// What was given.
        given: usize,
    },
    /// A variable is used where it has no value yet.
    #[error("{place}: variable {variable} is used before anything binds it")]
    Unbound {
        /// Where.
        place: String,
        /// The variable.
        variable: String,
    },
    /// An argument is neither a variable (`?x`) nor a constant.
    #[error("{place}: {argument:?} is neither a variable (?name) nor a constant of the domain")]
    BadArgument {
        /// Where.
        place: String,
        /// The argument.
        argument: String,
    },
    /// A cost is negative, NaN or infinite (A* needs costs ≥ 0).
    #[error("action {action}: the cost must be a finite number ≥ 0, not {cost}")]
    BadCost {
        /// The action.
        action: String,
        /// The cost given.
        cost: f64,
    },
    /// An action's conditions ask for a fact and for its absence: it can never apply.
    #[error("action {action}: it requires {fact} and its absence, so it can never apply")]
    NeverApplies {
        /// The action.
        action: String,
        /// The fact.
        fact: String,
    },
    /// An action both adds and deletes the same fact.
    #[error("action {action}: its effects both add and delete {fact}")]
    ContradictoryEffects {
        /// The action.
        action: String,
        /// The fact.
        fact: String,
    },
    /// The agent relation's rules do not end in a rule without conditions.
    #[error("agent_relation: the last rule must have no condition, so that every object has a relation")]
    NoDefaultRelation,
    /// A parameter accepts only kinds no object can have (the kinds are not observed).
    #[error("action {action}: parameter {parameter} accepts no kind an object of a world can have")]
    EmptyParameter {
        /// The action.
        action: String,
        /// The parameter.
        parameter: String,
    },
    /// A parameter is not written as a variable, or twice.
    #[error("action {action}: parameter {parameter:?} must be a variable, ?name, and appear once")]
    BadParameter {
        /// The action.
        action: String,
        /// The parameter as written.
        parameter: String,
    },
    /// An action has more parameters than [`MAX_PARAMETERS`].
    #[error("action {action}: {given} parameters; at most {MAX_PARAMETERS} are supported")]
    TooManyParameters {
        /// The action.
        action: String,
        /// How many it declares.
        given: usize,
    },
    /// A side has no action, or lists one twice.
    #[error("{side}: {message}")]
    BadSide {
        /// `imitator` or `demonstrator`.
        side: &'static str,
        /// What is wrong.
        message: String,
    },
    /// More relation values or kinds than [`MAX_VALUES`].
    #[error("{what}: {given} declared; at most {MAX_VALUES} are supported")]
    TooMany {
        /// Relation values or kinds.
        what: &'static str,
        /// How many.
        given: usize,
    },
    /// The domain has no observed kind: no world of it could show anything.
    #[error("the domain has no observed kind")]
    NothingObserved,
    /// A rule of the agent relation tests the agent relation itself.
    #[error("{place}: a rule of the agent relation cannot test a relation value (it would define itself)")]
    CircularRule {
        /// Which rule.
        place: String,
    },
}

/// Index of a kind in [`Domain::kinds`].
pub type KindId = u16;
/// Index of an action in [`Domain::actions`].
pub type ActionId = usize;

/// A checked kind.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Kind {
    /// Its name.
    pub name: String,
    /// Whether its objects are observed.
    pub observed: bool,
}

/// A checked predicate.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Predicate {
    /// Its name.
    pub name: String,
    /// Its number of arguments.
    pub arity: usize,
    /// Whether observers see its facts.
    pub observed: bool,
}

/// An argument of a fact or condition.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Term {
    /// A variable slot of the action or rule.
    Var(usize),
    /// A constant, by its index in [`Domain::constants`].
    Constant(usize),
}

/// A fact pattern: a predicate and its arguments.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct Atom {
    /// Index in [`Domain::predicates`].
    pub predicate: usize,
    /// One term per argument.
    pub args: Vec<Term>,
}

/// A checked condition.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Condition {
    /// The fact holds; the listed variable slots are bound by it (unbound before).
    Fact(Atom),
    /// The object's relation to the agent has the value (index in the relation's values).
    Relation(Term, u8),
    /// The thing is of the kind.
    Kind(Term, KindId),
    /// Two things differ.
    Distinct(Term, Term),
    /// The inner condition cannot be made to hold.
    Not(Box<Condition>),
}

/// A checked effect.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Effect {
    /// The fact holds after.
    Add(Atom),
    /// The fact no longer holds.
    Delete(Atom),
    /// The object leaves the world.
    Remove(Term),
    /// A conditional effect.
    When {
        /// Conditions, read in the state before.
        conditions: Vec<Condition>,
        /// Effects when they hold.
        then: Vec<Effect>,
        /// Effects when they do not.
        otherwise: Vec<Effect>,
    },
}

/// One parameter of a checked action: the kinds it accepts.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Parameter {
    /// Its variable's name, for messages.
    pub name: String,
    /// The kinds accepted.
    pub kinds: Vec<KindId>,
}

/// A checked action schema. Its first `parameters.len()` variable slots are the parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct ActionSchema {
    /// The action's name.
    pub name: String,
    /// Its parameters.
    pub parameters: Vec<Parameter>,
    /// How many variable slots it has in all (parameters first).
    pub slots: usize,
    /// Its default cost.
    pub cost: f64,
    /// Its preconditions, in order.
    pub require: Vec<Condition>,
    /// Its effects.
    pub effects: Vec<Effect>,
    /// The preconditions the interpreter tests as soon as the parameters they read are
    /// bound: `early[k]` once the first `k` are (see [`early_filters`]).
    pub early: Vec<Vec<Condition>>,
    /// The other preconditions, in order, tested once every parameter is bound.
    pub late: Vec<Condition>,
}

/// Splits an action's preconditions into filters tested early and the rest.
///
/// A *filter* binds no variable outside itself (a relation, a distinction, a kind or fact
/// test whose variables are bound, a negation) and reads only parameters, so it holds or not
/// whatever the other variables become: testing it as soon as its parameters are bound
/// prunes the enumeration without changing which groundings come out, or their order. The
/// household's "the gripper is empty" then costs one test per state instead of one per
/// pair of parameters.
pub fn early_filters(parameters: usize, require: &[Condition]) -> (Vec<Vec<Condition>>, Vec<Condition>) {
    let mut early = vec![Vec::new(); parameters + 1];
    let mut late = Vec::new();
    let mut bound: BTreeSet<usize> = (0..parameters).collect();
    for condition in require {
        let mut reads = BTreeSet::new();
        let mut binds = BTreeSet::new();
        scan(condition, &bound, &mut reads, &mut binds, false);
        if binds.is_empty() && reads.iter().all(|&s| s < parameters) {
            let stage = reads.iter().next_back().map_or(0, |&s| s + 1);
            early[stage].push(condition.clone());
        } else {
            late.push(condition.clone());
        }
        bound.extend(binds);
    }
    (early, late)
}

/// The slots a condition reads (bound before it) and binds (outside a negation).
fn scan(
    condition: &Condition,
    bound: &BTreeSet<usize>,
    reads: &mut BTreeSet<usize>,
    binds: &mut BTreeSet<usize>,
    inside_not: bool,
) {
    let mut term = |t: &Term, binding: bool| {
        if let Term::Var(s) = *t {
            if bound.contains(&s) {
                reads.insert(s);
            } else if binding && !inside_not {
                binds.insert(s);
            }
        }
    };
    match condition {
        Condition::Fact(atom) => atom.args.iter().for_each(|t| term(t, true)),
        Condition::Kind(t, _) => term(t, true),
        Condition::Relation(t, _) => term(t, false),
        Condition::Distinct(a, b) => {
            term(a, false);
            term(b, false);
        }
        Condition::Not(inner) => scan(inner, bound, reads, binds, true),
    }
}

/// A checked rule of the agent relation; slot 0 is `?object`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Rule {
    /// The value it gives (index in the values).
    pub value: u8,
    /// How many variable slots it has.
    pub slots: usize,
    /// Its conditions.
    pub when: Vec<Condition>,
}

/// `base` to the power `exp`, saturating: a bound past `u128` is as refused as one just
/// past a limit.
fn power(base: u128, exp: usize) -> u128 {
    (0..exp).fold(1u128, |acc, _| acc.saturating_mul(base))
}

/// A checked domain, ready to ground over a world's objects.
#[derive(Debug, Clone, PartialEq)]
pub struct Domain {
    /// The domain's name.
    pub name: String,
    /// The file it was checked from, kept to be stored and served as written.
    pub file: DomainFile,
    /// The kinds.
    pub kinds: Vec<Kind>,
    /// The constants: name and kind.
    pub constants: Vec<(String, KindId)>,
    /// The predicates.
    pub predicates: Vec<Predicate>,
    /// The agent relation's values.
    pub relation_values: Vec<String>,
    /// The agent relation's rules.
    pub rules: Vec<Rule>,
    /// The actions, in the file's order.
    pub actions: Vec<ActionSchema>,
    /// The imitator's actions.
    pub imitator: Vec<ActionId>,
    /// The demonstrator's actions.
    pub demonstrator: Vec<ActionId>,
}

impl Domain {
    /// Whether this is the household (the shipped file or a copy under its name), whose
    /// catalog and protocol are built in.
    pub fn is_household(&self) -> bool {
        self.name == Self::household().name
    }

    /// The names of the predicates an observer sees between two objects (a cup IN a
    /// cupboard), in the file's order: the relations a distance compares.
    pub fn observed_links(&self) -> impl Iterator<Item = &str> {
        self.predicates.iter().filter(|p| p.observed && p.arity == 2).map(|p| p.name.as_str())
    }

    /// An upper bound on the variable bindings the interpreter tries to list the successors
    /// of one state by `actions` and to read every object's relation to the agent, in a
    /// world of `objects` objects: each parameter ranges over the objects, every other
    /// variable over the objects and the constants. Conditions prune far below it; a server
    /// refuses a domain past its limit, since one state could otherwise take minutes.
    pub fn bindings_per_state(&self, actions: &[ActionId], objects: usize) -> u128 {
        let universe = self.universe(objects);
        let acting = actions.iter().filter_map(|&id| self.actions.get(id)).map(|a| {
            let parameters = a.parameters.len();
            power(objects as u128, parameters).saturating_mul(power(universe, a.slots.saturating_sub(parameters)))
        });
        let relating =
            self.rules.iter().map(|r| (objects as u128).saturating_mul(power(universe, r.slots.saturating_sub(1))));
        acting.chain(relating).fold(0u128, u128::saturating_add)
    }

    /// The bindings one action of schema `id` tries once its parameters are bound (as a
    /// scripted demonstration applies it): its other variables over objects and constants.
    pub fn bindings_per_application(&self, id: ActionId, objects: usize) -> u128 {
        self.actions.get(id).map_or(0, |a| power(self.universe(objects), a.slots.saturating_sub(a.parameters.len())))
    }

    /// How many facts a state of a world of `objects` objects can hold: its size in bits.
    pub fn state_bits(&self, objects: usize) -> u128 {
        let universe = self.universe(objects);
        self.predicates.iter().map(|p| power(universe, p.arity)).fold(0u128, u128::saturating_add)
    }

    /// How many things a variable can stand for in a world of `objects` objects: the
    /// objects and the constants.
    fn universe(&self, objects: usize) -> u128 {
        (objects + self.constants.len()) as u128
    }

    /// Parses and checks a domain file.
    pub fn parse(json: &str) -> Result<Self, DomainError> {
        let file: DomainFile = serde_json::from_str(json).map_err(|e| DomainError::Parse(e.to_string()))?;
        Self::new(file)
    }

    /// Checks a domain file.
    pub fn new(file: DomainFile) -> Result<Self, DomainError> {
        unique("kind", file.kinds.iter().map(|k| k.name.as_str()))?;
        unique("predicate", file.predicates.iter().map(|p| p.name.as_str()))?;
        unique("action", file.actions.iter().map(|a| a.name.as_str()))?;
        unique("relation value", file.agent_relation.values.iter().map(String::as_str))?;
        unique("constant", file.constants.iter().map(|c| c.name.as_str()))?;
        if let Some(c) = file.constants.iter().find(|c| c.name.starts_with('?')) {
            return Err(DomainError::Duplicate { what: "constant (a name starting with ?)", name: c.name.clone() });
        }
        for (what, given) in [
            ("agent_relation.values", file.agent_relation.values.len()),
            ("kinds", file.kinds.len()),
            ("constants", file.constants.len()),
        ] {
            if given > MAX_VALUES {
                return Err(DomainError::TooMany { what, given });
            }
        }
        let kinds: Vec<Kind> = file.kinds.iter().map(|k| Kind { name: k.name.clone(), observed: k.observed }).collect();
        if !kinds.iter().any(|k| k.observed) {
            return Err(DomainError::NothingObserved);
        }
        let mut predicates = Vec::new();
        for p in &file.predicates {
            if p.arity > MAX_ARITY {
                return Err(DomainError::Arity {
                    place: format!("predicate {}", p.name),
                    predicate: p.name.clone(),
                    expected: MAX_ARITY,
                    given: p.arity,
                });
            }
            predicates.push(Predicate { name: p.name.clone(), arity: p.arity, observed: p.observed });
        }
        let mut names = Names { file: &file, kinds: &kinds, predicates: &predicates, constants: Vec::new() };
        let mut constants = Vec::new();
        for c in &file.constants {
            let kind = names.kind(&format!("constant {}", c.name), &c.kind)?;
            constants.push((c.name.clone(), kind));
        }
        names.constants = constants.iter().map(|(n, _)| n.clone()).collect();

        let rules = rules(&names, &file.agent_relation.rules)?;
        let actions = file.actions.iter().map(|a| action(&names, a)).collect::<Result<Vec<_>, _>>()?;
        let side = |side: &'static str, list: &[String]| -> Result<Vec<ActionId>, DomainError> {
            if list.is_empty() {
                return Err(DomainError::BadSide { side, message: "it has no action".into() });
            }
            let mut ids = Vec::new();
            for name in list {
                let id = actions.iter().position(|a| &a.name == name).ok_or_else(|| DomainError::Undeclared {
                    place: side.into(),
                    what: "action",
                    name: name.clone(),
                })?;
                if ids.contains(&id) {
                    return Err(DomainError::BadSide { side, message: format!("it lists {name} twice") });
                }
                ids.push(id);
            }
            ids.sort_unstable();
            Ok(ids)
        };
        let imitator = side("imitator", &file.imitator)?;
        let demonstrator = side("demonstrator", &file.demonstrator)?;
        Ok(Self {
            name: file.domain.clone(),
            kinds,
            constants,
            predicates,
            relation_values: file.agent_relation.values.clone(),
            rules,
            actions,
            imitator,
            demonstrator,
            file,
        })
    }

    /// The kind with this name.
    pub fn kind(&self, name: &str) -> Option<KindId> {
        self.kinds.iter().position(|k| k.name == name).map(|i| i as KindId)
    }

    /// The action with this name.
    pub fn action(&self, name: &str) -> Option<ActionId> {
        self.actions.iter().position(|a| a.name == name)
    }

    /// The relation value with this name.
    pub fn relation_value(&self, name: &str) -> Option<u8> {
        self.relation_values.iter().position(|v| v == name).map(|i| i as u8)
    }
}

fn unique<'a>(what: &'static str, names: impl Iterator<Item = &'a str>) -> Result<(), DomainError> {
    let mut seen = BTreeSet::new();
    for name in names {
        if name.trim().is_empty() || !seen.insert(name) {
            return Err(DomainError::Duplicate { what, name: name.to_owned() });
        }
    }
    Ok(())
}

/// Name resolution shared by rules and actions.
struct Names<'a> {
    file: &'a DomainFile,
    kinds: &'a [Kind],
    predicates: &'a [Predicate],
    constants: Vec<String>,
}

impl Names<'_> {
    fn kind(&self, place: &str, name: &str) -> Result<KindId, DomainError> {
        self.kinds.iter().position(|k| k.name == name).map(|i| i as KindId).ok_or_else(|| DomainError::Undeclared {
            place: place.into(),
            what: "kind",
            name: name.into(),
        })
    }

    fn value(&self, place: &str, name: &str) -> Result<u8, DomainError> {
        let values = &self.file.agent_relation.values;
        values.iter().position(|v| v == name).map(|i| i as u8).ok_or_else(|| DomainError::Undeclared {
            place: place.into(),
            what: "relation value",
            name: name.into(),
        })
    }
}

/// The variables of one action or rule while it is checked: names by slot, and which slots
/// are bound at the current point of the condition list.
struct Scope<'a> {
    names: &'a Names<'a>,
    place: String,
    slots: Vec<String>,
    bound: Vec<bool>,
}

impl Scope<'_> {
    /// A term; `binds`: an unbound variable gets a slot and is bound (fact and kind
    /// conditions), otherwise it must already be bound.
    fn term(&mut self, argument: &str, binds: bool) -> Result<Term, DomainError> {
        if argument.starts_with('?') && argument.len() > 1 {
            let slot = match self.slots.iter().position(|s| s == argument) {
                Some(slot) => slot,
                None => {
                    self.slots.push(argument.to_owned());
                    self.bound.push(false);
                    self.slots.len() - 1
                }
            };
            if !self.bound[slot] {
                if !binds {
                    return Err(DomainError::Unbound { place: self.place.clone(), variable: argument.into() });
                }
                self.bound[slot] = true;
            }
            return Ok(Term::Var(slot));
        }
        match self.names.constants.iter().position(|c| c == argument) {
            Some(i) => Ok(Term::Constant(i)),
            None => Err(DomainError::BadArgument { place: self.place.clone(), argument: argument.into() }),
        }
    }

    fn atom(&mut self, fact: &[String], binds: bool) -> Result<Atom, DomainError> {
        let Some((name, args)) = fact.split_first() else {
            return Err(DomainError::Arity {
                place: self.place.clone(),
                predicate: "a fact".into(),
                expected: 1,
                given: 0,
            });
        };
        let predicate = self.names.predicates.iter().position(|p| &p.name == name).ok_or_else(|| {
            DomainError::Undeclared { place: self.place.clone(), what: "predicate", name: name.clone() }
        })?;
        let arity = self.names.predicates[predicate].arity;
        if args.len() != arity {
            return Err(DomainError::Arity {
                place: self.place.clone(),
                predicate: name.clone(),
                expected: arity,
                given: args.len(),
            });
        }
        let args = args.iter().map(|a| self.term(a, binds)).collect::<Result<Vec<_>, _>>()?;
        Ok(Atom { predicate, args })
    }

    fn condition(&mut self, condition: &ConditionFile) -> Result<Condition, DomainError> {
        Ok(match condition {
            ConditionFile::Fact(fact) => Condition::Fact(self.atom(fact, true)?),
            ConditionFile::Relation([object, value]) => {
                let term = self.term(object, false)?;
                Condition::Relation(term, self.names.value(&self.place, value)?)
            }
            ConditionFile::Kind([object, kind]) => {
                let kind = self.names.kind(&self.place, kind)?;
                Condition::Kind(self.term(object, true)?, kind)
            }
            ConditionFile::Distinct([a, b]) => Condition::Distinct(self.term(a, false)?, self.term(b, false)?),
            ConditionFile::Not(inner) => {
                // What the inner condition binds stays inside it.
                let bound = self.bound.clone();
                let inner = self.condition(inner)?;
                self.bound = bound;
                self.bound.resize(self.slots.len(), false);
                Condition::Not(Box::new(inner))
            }
        })
    }

    fn conditions(&mut self, conditions: &[ConditionFile]) -> Result<Vec<Condition>, DomainError> {
        conditions.iter().map(|c| self.condition(c)).collect()
    }

    fn effect(&mut self, effect: &EffectFile) -> Result<Effect, DomainError> {
        Ok(match effect {
            EffectFile::Add(fact) => Effect::Add(self.atom(fact, false)?),
            EffectFile::Delete(fact) => Effect::Delete(self.atom(fact, false)?),
            EffectFile::Remove(object) => match self.term(object, false)? {
                Term::Constant(_) => {
                    // Constants are part of every world of the domain; none can leave it.
                    return Err(DomainError::BadArgument { place: self.place.clone(), argument: object.clone() });
                }
                term => Effect::Remove(term),
            },
            EffectFile::When(when) => {
                let bound = self.bound.clone();
                let conditions = self.conditions(&when.conditions)?;
                // The condition's own variables do not reach its effects.
                self.bound = bound;
                self.bound.resize(self.slots.len(), false);
                let then = when.then.iter().map(|e| self.effect(e)).collect::<Result<_, _>>()?;
                let otherwise = when.otherwise.iter().map(|e| self.effect(e)).collect::<Result<_, _>>()?;
                Effect::When { conditions, then, otherwise }
            }
        })
    }
}

fn rules(names: &Names<'_>, rules: &[RuleFile]) -> Result<Vec<Rule>, DomainError> {
    if rules.last().is_none_or(|r| !r.when.is_empty()) {
        return Err(DomainError::NoDefaultRelation);
    }
    let mut out = Vec::new();
    for (i, rule) in rules.iter().enumerate() {
        let place = format!("agent_relation rule {} ({})", i + 1, rule.value);
        let value = names.value(&place, &rule.value)?;
        let mut scope = Scope { names, place, slots: vec!["?object".into()], bound: vec![true] };
        let when = scope.conditions(&rule.when)?;
        if when.iter().any(tests_relation) {
            return Err(DomainError::CircularRule { place: scope.place });
        }
        out.push(Rule { value, slots: scope.slots.len(), when });
    }
    Ok(out)
}

fn tests_relation(condition: &Condition) -> bool {
    match condition {
        Condition::Relation(..) => true,
        Condition::Not(inner) => tests_relation(inner),
        _ => false,
    }
}

fn action(names: &Names<'_>, action: &ActionFile) -> Result<ActionSchema, DomainError> {
    let place = format!("action {}", action.name);
    if !action.cost.is_finite() || action.cost < 0.0 {
        return Err(DomainError::BadCost { action: action.name.clone(), cost: action.cost });
    }
    if action.parameters.len() > MAX_PARAMETERS {
        return Err(DomainError::TooManyParameters { action: action.name.clone(), given: action.parameters.len() });
    }
    let mut scope = Scope { names, place: place.clone(), slots: Vec::new(), bound: Vec::new() };
    let mut parameters = Vec::new();
    for p in &action.parameters {
        if !p.name.starts_with('?') || p.name.len() < 2 || scope.slots.contains(&p.name) {
            return Err(DomainError::BadParameter { action: action.name.clone(), parameter: p.name.clone() });
        }
        let kinds: Vec<KindId> = if p.kinds.is_empty() {
            (0..names.kinds.len()).filter(|&k| names.kinds[k].observed).map(|k| k as KindId).collect()
        } else {
            p.kinds.iter().map(|k| names.kind(&place, k)).collect::<Result<_, _>>()?
        };
        if !kinds.iter().any(|&k| names.kinds[k as usize].observed) {
            return Err(DomainError::EmptyParameter { action: action.name.clone(), parameter: p.name.clone() });
        }
        scope.slots.push(p.name.clone());
        scope.bound.push(true);
        parameters.push(Parameter { name: p.name.clone(), kinds });
    }
    let require = scope.conditions(&action.require)?;
    let effects = action.effects.iter().map(|e| scope.effect(e)).collect::<Result<Vec<_>, _>>()?;
    let show = |atom: &Atom| {
        let args: Vec<&str> = atom
            .args
            .iter()
            .map(|t| match *t {
                Term::Var(s) => scope.slots[s].as_str(),
                Term::Constant(c) => names.constants[c].as_str(),
            })
            .collect();
        format!("{}({})", names.predicates[atom.predicate].name, args.join(", "))
    };
    for c in &require {
        if let Condition::Fact(atom) = c {
            if require.contains(&Condition::Not(Box::new(Condition::Fact(atom.clone())))) {
                return Err(DomainError::NeverApplies { action: action.name.clone(), fact: show(atom) });
            }
        }
    }
    for e in &effects {
        if let Effect::Add(atom) = e {
            if effects.contains(&Effect::Delete(atom.clone())) {
                return Err(DomainError::ContradictoryEffects { action: action.name.clone(), fact: show(atom) });
            }
        }
    }
    let (early, late) = early_filters(parameters.len(), &require);
    Ok(ActionSchema {
        name: action.name.clone(),
        slots: scope.slots.len(),
        parameters,
        cost: action.cost,
        require,
        effects,
        early,
        late,
    })
}

#[cfg(test)]
pub(crate) mod tests {
    use serde_json::{Value, json};

    use super::*;
    use crate::domain::HOUSEHOLD_JSON;

    /// The bounds a server checks a domain against, for the shipped domains with 8 objects
    /// (`docs/domains.md` quotes the kitchen's).
    #[test]
    fn the_shipped_domains_bind_few_variables_per_state() {
        let kitchen = Domain::parse(include_str!("../../domains/kitchen.json")).expect("valid");
        let bindings = kitchen.bindings_per_state(&kitchen.imitator, 8);
        assert!(bindings < 3_000, "{bindings}");
        assert_eq!(kitchen.state_bits(8), 261);
        for file in [HOUSEHOLD_JSON, include_str!("../../domains/workshop.json")] {
            let domain = Domain::parse(file).expect("valid");
            assert!(domain.bindings_per_state(&domain.imitator, 8) < 100_000, "{}", domain.name);
            assert!(domain.demonstrator.iter().all(|&a| domain.bindings_per_application(a, 8) < 10_000_000));
        }
    }

    fn household() -> Value {
        serde_json::from_str(HOUSEHOLD_JSON).expect("json")
    }

    fn check(file: Value) -> Result<Domain, DomainError> {
        Domain::parse(&file.to_string())
    }

    fn action<'a>(file: &'a mut Value, name: &str) -> &'a mut Value {
        let actions = file["actions"].as_array_mut().expect("actions");
        actions.iter_mut().find(|a| a["name"] == name).expect("the action")
    }

    #[test]
    fn the_household_file_is_valid_and_keeps_the_reports_sides() {
        let domain = Domain::household();
        let names = |ids: &[ActionId]| ids.iter().map(|&i| domain.actions[i].name.clone()).collect::<Vec<_>>();
        assert_eq!(names(&domain.imitator), ["move", "grab", "drop"]);
        assert_eq!(names(&domain.demonstrator), ["move", "grab", "drop", "push"]);
        assert_eq!(domain.relation_values, ["NEXT", "AWAY", "HELD"]);
    }

    #[test]
    fn filters_on_parameters_are_tested_as_soon_as_their_parameters_are_bound() {
        let domain = Domain::household();
        let push = &domain.actions[domain.action("push").expect("push")];
        let sizes: Vec<usize> = push.early.iter().map(Vec::len).collect();
        // The empty gripper before any parameter, ?object NEXT after the first, ?target AWAY
        // and the distinction after the second; where the two stand binds, so it stays late.
        assert_eq!(sizes, [1, 1, 2]);
        assert_eq!(push.late.len(), 2);
        assert!(push.late.iter().all(|c| matches!(c, Condition::Fact(_))));
    }

    #[test]
    fn an_undeclared_relation_value_is_refused_with_its_place() {
        let mut file = household();
        action(&mut file, "move")["require"][0] = json!({"relation": ["?target", "FAR"]});
        let error = check(file).expect_err("refused");
        assert_eq!(
            error,
            DomainError::Undeclared { place: "action move".into(), what: "relation value", name: "FAR".into() }
        );
        assert_eq!(error.to_string(), "action move: relation value \"FAR\" is not declared");
    }

    #[test]
    fn a_parameter_kind_that_no_object_can_have_is_refused() {
        let mut file = household();
        action(&mut file, "grab")["parameters"][0]["kinds"] = json!(["liquid"]);
        assert!(matches!(check(file), Err(DomainError::Undeclared { what: "kind", .. })));
        let mut file = household();
        action(&mut file, "grab")["parameters"][0]["kinds"] = json!(["floor"]);
        assert_eq!(
            check(file),
            Err(DomainError::EmptyParameter { action: "grab".into(), parameter: "?object".into() })
        );
    }

    #[test]
    fn an_action_that_requires_a_fact_and_its_absence_is_refused() {
        let mut file = household();
        let require = action(&mut file, "drop")["require"].as_array_mut().expect("list");
        require.push(json!({"not": {"fact": ["held", "?object"]}}));
        assert_eq!(check(file), Err(DomainError::NeverApplies { action: "drop".into(), fact: "held(?object)".into() }));
    }

    #[test]
    fn an_action_that_adds_and_deletes_one_fact_is_refused() {
        let mut file = household();
        let effects = action(&mut file, "grab")["effects"].as_array_mut().expect("list");
        effects.push(json!({"delete": ["held", "?object"]}));
        assert_eq!(
            check(file),
            Err(DomainError::ContradictoryEffects { action: "grab".into(), fact: "held(?object)".into() })
        );
    }

    #[test]
    fn unbound_variables_wrong_arities_and_unknown_predicates_are_refused() {
        let mut file = household();
        action(&mut file, "move")["effects"][1] = json!({"add": ["agent-at", "?nowhere"]});
        assert_eq!(check(file), Err(DomainError::Unbound { place: "action move".into(), variable: "?nowhere".into() }));
        let mut file = household();
        action(&mut file, "move")["require"][1] = json!({"fact": ["at", "?target"]});
        assert!(matches!(check(file), Err(DomainError::Arity { expected: 2, given: 1, .. })));
        let mut file = household();
        action(&mut file, "move")["require"][1] = json!({"fact": ["on", "?target", "?spot"]});
        assert!(matches!(check(file), Err(DomainError::Undeclared { what: "predicate", .. })));
        let mut file = household();
        action(&mut file, "move")["require"][1] = json!({"fact": ["at", "?target", "ceiling"]});
        assert!(matches!(check(file), Err(DomainError::BadArgument { .. })));
        // A variable bound inside a negation or a conditional's test stays there.
        let mut file = household();
        action(&mut file, "grab")["effects"][1] = json!({"add": ["held", "?any"]});
        assert!(matches!(check(file), Err(DomainError::Unbound { .. })));
        let mut file = household();
        action(&mut file, "drop")["effects"][1]["when"]["then"] = json!([{"remove": "?bin"}]);
        assert!(matches!(check(file), Err(DomainError::Unbound { .. })));
    }

    #[test]
    fn costs_sides_rules_and_names_are_checked() {
        let mut file = household();
        action(&mut file, "push")["cost"] = json!(-1);
        assert!(matches!(check(file), Err(DomainError::BadCost { .. })));
        let mut file = household();
        file["demonstrator"] = json!(["move", "fly"]);
        assert!(matches!(check(file), Err(DomainError::Undeclared { what: "action", .. })));
        let mut file = household();
        file["imitator"] = json!([]);
        assert!(matches!(check(file), Err(DomainError::BadSide { side: "imitator", .. })));
        let mut file = household();
        file["agent_relation"]["rules"].as_array_mut().expect("rules").pop();
        assert_eq!(check(file), Err(DomainError::NoDefaultRelation));
        let mut file = household();
        file["agent_relation"]["rules"][0]["when"] = json!([{"relation": ["?object", "NEXT"]}]);
        assert!(matches!(check(file), Err(DomainError::CircularRule { .. })));
        let mut file = household();
        file["kinds"].as_array_mut().expect("kinds").push(json!({"name": "fixed"}));
        assert!(matches!(check(file), Err(DomainError::Duplicate { what: "kind", .. })));
        let mut file = household();
        action(&mut file, "drop")["effects"][1]["when"]["then"] = json!([{"remove": "floor"}]);
        assert!(matches!(check(file), Err(DomainError::BadArgument { .. })));
        let mut file = household();
        action(&mut file, "push")["parameters"] =
            json!([{"name": "?a"}, {"name": "?b"}, {"name": "?c"}, {"name": "?d"}, {"name": "?e"}]);
        assert_eq!(check(file), Err(DomainError::TooManyParameters { action: "push".into(), given: 5 }));
        let mut file = household();
        action(&mut file, "move")["parameters"][0]["name"] = json!("target");
        assert_eq!(
            check(file).map_err(|e| e.to_string()),
            Err("action move: parameter \"target\" must be a variable, ?name, and appear once".to_owned())
        );
        let mut file = household();
        file["agent_relation"]["values"] = json!((0..65).map(|i| format!("V{i}")).collect::<Vec<_>>());
        assert_eq!(check(file), Err(DomainError::TooMany { what: "agent_relation.values", given: 65 }));
        let mut file = household();
        file["unknown_field"] = json!(1);
        assert!(matches!(check(file), Err(DomainError::Parse(_))));
    }
}
