//! A domain grounded over one world's objects: states as bit sets of facts, which actions
//! apply, what they change, and each object's relation to the agent.
//!
//! The *universe* of a world is its objects (in the world's order) followed by the domain's
//! constants. A state holds one bit per object (present or removed) and one per ground fact.
//! Everything is enumerated in a fixed order (actions in the domain's order, parameters over
//! objects in the world's order, then bound variables over the universe), so that a search
//! over these successors is as deterministic as one over the built-in simulator's; where the
//! world's order must not decide, the planner orders successors itself.

use std::fmt;
use std::sync::Arc;

use super::check::{ActionId, ActionSchema, Atom, Condition, Domain, Effect, KindId, Term};

/// A state of a grounded world: which objects are present and which facts hold.
#[derive(Debug, Clone, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct FactState {
    bits: Bits,
}

/// How many 64-bit words a state keeps inline: the household's states up to 13 objects.
const INLINE_WORDS: usize = 4;

/// The version of the bit layout [`GroundWorld::new`] gives a world's facts (predicates in
/// the file's order, each over the universe of objects then constants). A state stored as
/// its bits ([`FactState::bits`]) names it, and one stored under another is refused when read:
/// change it with the layout.
pub const LAYOUT: u32 = 1;

/// The most words a state read back may have (a stored state is not trusted to be small).
const MAX_WORDS: usize = 1 << 16;

/// A state's bits, inline while they fit: the planner clones a state for every successor,
/// and the built-in household state it stands beside costs one allocation, not two.
#[derive(Debug, Clone, PartialEq, Eq, Hash, PartialOrd, Ord)]
enum Bits {
    Inline([u64; INLINE_WORDS]),
    Heap(Box<[u64]>),
}

impl FactState {
    fn empty(words: usize) -> Self {
        let bits =
            if words <= INLINE_WORDS { Bits::Inline([0; INLINE_WORDS]) } else { Bits::Heap(vec![0; words].into()) };
        Self { bits }
    }

    /// The facts that hold, by bit index, and how many words the state keeps: with those a
    /// state is written down and read back ([`FactState::from_bits`]) in the same world.
    pub fn bits(&self) -> (Vec<u32>, usize) {
        let words = self.words();
        let set = (0..words.len() * 64).filter(|&bit| self.get(bit)).map(|bit| bit as u32).collect();
        (set, words.len())
    }

    /// The state written as [`FactState::bits`] gave it; `None` for a bit past its words.
    pub fn from_bits(set: &[u32], words: usize) -> Option<Self> {
        if words == 0 || words > MAX_WORDS {
            return None;
        }
        let mut state = Self::empty(words);
        let capacity = state.words().len() * 64;
        for &bit in set {
            if bit as usize >= capacity {
                return None;
            }
            state.set(bit as usize, true);
        }
        Some(state)
    }

    fn words(&self) -> &[u64] {
        match &self.bits {
            Bits::Inline(words) => words,
            Bits::Heap(words) => words,
        }
    }

    fn get(&self, bit: usize) -> bool {
        self.words()[bit / 64] >> (bit % 64) & 1 == 1
    }

    fn set(&mut self, bit: usize, on: bool) {
        let mask = 1u64 << (bit % 64);
        let words: &mut [u64] = match &mut self.bits {
            Bits::Inline(words) => words,
            Bits::Heap(words) => words,
        };
        if on {
            words[bit / 64] |= mask;
        } else {
            words[bit / 64] &= !mask;
        }
    }
}

/// One grounded action: the schema and the objects its parameters stand for.
#[derive(Debug, Clone, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct GroundAction {
    /// The schema, by its index in the domain.
    pub action: ActionId,
    /// The universe index of each parameter.
    pub args: Vec<usize>,
}

/// Why a world cannot be grounded in a domain.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum GroundError {
    /// An object's kind is not one of the domain's, or not an observed one.
    #[error("object {object}: kind {kind:?} is not an observed kind of domain {domain}")]
    UnknownKind {
        /// The object's index.
        object: usize,
        /// The kind given.
        kind: String,
        /// The domain.
        domain: String,
    },
    /// A fact names something the world does not have, or has the wrong arity.
    #[error("fact {fact}: {reason}")]
    BadFact {
        /// The fact as given.
        fact: String,
        /// What is wrong.
        reason: String,
    },
}

/// A domain over one world's objects.
#[derive(Clone)]
pub struct GroundWorld {
    domain: Arc<Domain>,
    /// The kind of each universe element.
    kinds: Vec<KindId>,
    n_objects: usize,
    /// The first bit of each predicate's facts.
    offsets: Vec<usize>,
    words: usize,
}

/// Variable values while conditions are solved: a universe index per slot, once bound.
type Binding = Vec<Option<usize>>;

impl fmt::Debug for GroundWorld {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("GroundWorld").field("domain", &self.domain.name).field("kinds", &self.kinds).finish()
    }
}

impl GroundWorld {
    /// Grounds `domain` over objects of the given kinds (by name), in the world's order.
    pub fn new(domain: Arc<Domain>, object_kinds: &[&str]) -> Result<Self, GroundError> {
        let mut kinds = Vec::with_capacity(object_kinds.len() + domain.constants.len());
        for (object, name) in object_kinds.iter().enumerate() {
            match domain.kind(name) {
                Some(k) if domain.kinds[k as usize].observed => kinds.push(k),
                _ => {
                    return Err(GroundError::UnknownKind {
                        object,
                        kind: (*name).to_owned(),
                        domain: domain.name.clone(),
                    });
                }
            }
        }
        kinds.extend(domain.constants.iter().map(|(_, k)| *k));
        let universe = kinds.len();
        let mut offsets = Vec::with_capacity(domain.predicates.len());
        let mut bit = object_kinds.len();
        for p in &domain.predicates {
            offsets.push(bit);
            bit += universe.pow(p.arity as u32);
        }
        Ok(Self { domain, kinds, n_objects: object_kinds.len(), offsets, words: bit.div_ceil(64) })
    }

    /// The domain.
    pub fn domain(&self) -> &Domain {
        &self.domain
    }

    /// The domain, shared.
    pub fn shared_domain(&self) -> &Arc<Domain> {
        &self.domain
    }

    /// How many objects the world has (constants not counted).
    pub fn n_objects(&self) -> usize {
        self.n_objects
    }

    /// The universe index of the domain's constant with this name.
    pub fn constant(&self, name: &str) -> Option<usize> {
        self.domain.constants.iter().position(|(n, _)| n == name).map(|c| self.n_objects + c)
    }

    /// A state with every object present and exactly the given facts, each a predicate
    /// name and universe indices.
    pub fn state(&self, facts: &[(&str, Vec<usize>)]) -> Result<FactState, GroundError> {
        let mut state = FactState::empty(self.words);
        for object in 0..self.n_objects {
            state.set(object, true);
        }
        for (name, args) in facts {
            let shown = format!("{name}{args:?}");
            let Some(p) = self.domain.predicates.iter().position(|p| &p.name == name) else {
                return Err(GroundError::BadFact { fact: shown, reason: "no such predicate".into() });
            };
            if args.len() != self.domain.predicates[p].arity || args.iter().any(|&a| a >= self.kinds.len()) {
                return Err(GroundError::BadFact { fact: shown, reason: "wrong arguments".into() });
            }
            state.set(self.bit(p, args), true);
        }
        Ok(state)
    }

    /// The state with `object` removed from the world (its facts stay, as after a removal).
    pub fn without(&self, state: &FactState, object: usize) -> FactState {
        self.changed(state, &Change { remove: vec![object], ..Change::default() })
    }

    /// Whether object `object` is present (not removed).
    pub fn present(&self, state: &FactState, object: usize) -> bool {
        object < self.n_objects && state.get(object)
    }

    /// Whether the fact `predicate(args)` holds.
    pub fn holds(&self, state: &FactState, predicate: usize, args: &[usize]) -> bool {
        state.get(self.bit(predicate, args))
    }

    fn bit(&self, predicate: usize, args: &[usize]) -> usize {
        let universe = self.kinds.len();
        self.offsets[predicate] + args.iter().rev().fold(0, |acc, &a| acc * universe + a)
    }

    /// The facts of the domain's observed binary predicates between present objects (not
    /// constants): (predicate, first object, second object), by predicate, then objects.
    pub fn observed_links(&self, state: &FactState) -> Vec<(usize, usize, usize)> {
        let mut links = Vec::new();
        for (p, predicate) in self.domain.predicates.iter().enumerate() {
            if !predicate.observed || predicate.arity != 2 {
                continue;
            }
            for a in (0..self.n_objects).filter(|&a| self.present(state, a)) {
                for b in (0..self.n_objects).filter(|&b| self.present(state, b)) {
                    if self.holds(state, p, &[a, b]) {
                        links.push((p, a, b));
                    }
                }
            }
        }
        links
    }

    /// Each object's relation to the agent (index in the domain's values), `None` for an
    /// object that is removed. Constants are not observed and not listed.
    pub fn relations(&self, state: &FactState) -> Vec<Option<u8>> {
        let slots = self.domain.rules.iter().map(|r| r.slots).max().unwrap_or(1);
        let mut binding: Binding = vec![None; slots];
        (0..self.n_objects)
            .map(|object| {
                if !self.present(state, object) {
                    return None;
                }
                self.domain.rules.iter().find_map(|rule| {
                    binding.fill(None);
                    binding[0] = Some(object);
                    let holds = self.exists(state, &[], &rule.when, &mut binding);
                    holds.then_some(rule.value)
                })
            })
            .collect()
    }

    /// Every grounded action of `actions` (schema and cost) that applies in `state`, with
    /// the state it leads to and its cost, in the fixed order of the module documentation.
    pub fn successors(
        &self,
        actions: &[(ActionId, f64)],
        state: &FactState,
        out: &mut Vec<(GroundAction, FactState, f64)>,
    ) {
        let relations = self.relations(state);
        let mut change = Change::default();
        for &(id, cost) in actions {
            let Some(schema) = self.domain.actions.get(id) else { continue };
            let mut binding: Binding = vec![None; schema.slots];
            self.parameters(state, &relations, id, 0, &mut binding, &mut |binding| {
                change.add.clear();
                change.delete.clear();
                change.remove.clear();
                self.effects(state, &relations, &schema.effects, binding, &mut change);
                let args = binding[..schema.parameters.len()].iter().map(|b| b.unwrap_or(usize::MAX)).collect();
                out.push((GroundAction { action: id, args }, self.changed(state, &change), cost));
            });
        }
    }

    /// Why `action` does not apply in `state`: the parameter that is not of an accepted
    /// kind (or is gone), or the first precondition, in the file's order, that the ones
    /// before it leave unsatisfiable. `None` when it applies (or the schema is unknown).
    pub fn why_not(&self, state: &FactState, action: &GroundAction) -> Option<String> {
        let file = self.domain.file.actions.get(action.action)?;
        let (schema, mut binding) = match self.bind(state, action) {
            Ok(bound) => bound,
            Err(why) => return Some(why),
        };
        let relations = self.relations(state);
        for k in 0..schema.require.len() {
            if !self.exists(state, &relations, &schema.require[..=k], &mut binding) {
                let written = file.require.get(k).and_then(|c| serde_json::to_string(c).ok()).unwrap_or_default();
                return Some(format!("its condition {written} does not hold"));
            }
        }
        None
    }

    /// The state after `action`: its first grounding with these objects, in the order
    /// [`GroundWorld::successors`] lists them; `None` when it does not apply. Only this
    /// action's other variables are enumerated, not every object for its parameters.
    pub fn apply(&self, state: &FactState, action: &GroundAction) -> Option<FactState> {
        let (schema, mut binding) = self.bind(state, action).ok()?;
        let relations = self.relations(state);
        // With every parameter bound, each stage of early filters can be tested at once.
        if schema.early.iter().any(|stage| !stage.is_empty() && !self.exists(state, &relations, stage, &mut binding)) {
            return None;
        }
        let mut next = None;
        self.solve(state, &relations, &schema.late, 0, &mut binding, &mut |binding| {
            let mut change = Change::default();
            self.effects(state, &relations, &schema.effects, binding, &mut change);
            next = Some(self.changed(state, &change));
            false
        });
        next
    }

    /// An action's schema with its parameters bound to the action's objects, or why the
    /// objects cannot stand for them.
    fn bind(&self, state: &FactState, action: &GroundAction) -> Result<(&ActionSchema, Binding), String> {
        let schema = self.domain.actions.get(action.action).ok_or("it is not an action of the domain")?;
        if action.args.len() != schema.parameters.len() {
            return Err(format!("it takes {} object(s), not {}", schema.parameters.len(), action.args.len()));
        }
        let mut binding: Binding = vec![None; schema.slots];
        for (i, (parameter, &object)) in schema.parameters.iter().zip(&action.args).enumerate() {
            if !self.present(state, object) {
                return Err(format!("{} stands for an object that is no longer there", parameter.name));
            }
            if !parameter.kinds.contains(&self.kinds[object]) {
                let kind = &self.domain.kinds[self.kinds[object] as usize].name;
                return Err(format!("{} is of kind {kind}, which the action does not accept", parameter.name));
            }
            binding[i] = Some(object);
        }
        Ok((schema, binding))
    }

    fn parameters(
        &self,
        state: &FactState,
        relations: &[Option<u8>],
        id: ActionId,
        i: usize,
        binding: &mut Binding,
        visit: &mut dyn FnMut(&mut Binding),
    ) {
        let schema = &self.domain.actions[id];
        if !schema.early[i].is_empty() && !self.exists(state, relations, &schema.early[i], binding) {
            return;
        }
        if i == schema.parameters.len() {
            self.solve(state, relations, &schema.late, 0, binding, &mut |b| {
                visit(b);
                true
            });
            return;
        }
        for object in 0..self.n_objects {
            if self.present(state, object) && schema.parameters[i].kinds.contains(&self.kinds[object]) {
                binding[i] = Some(object);
                self.parameters(state, relations, id, i + 1, binding, visit);
            }
        }
        binding[i] = None;
    }

    /// Whether `conditions` can be made to hold from `binding` (restored afterwards).
    fn exists(
        &self,
        state: &FactState,
        relations: &[Option<u8>],
        conditions: &[Condition],
        binding: &mut Binding,
    ) -> bool {
        let mut found = false;
        self.solve(state, relations, conditions, 0, binding, &mut |_| {
            found = true;
            false
        });
        found
    }

    /// Calls `visit` with every binding that makes `conditions[i..]` hold, in enumeration
    /// order, while it returns `true`; returns `false` once a visit asked to stop. Leaves
    /// `binding` as it found it.
    fn solve(
        &self,
        state: &FactState,
        relations: &[Option<u8>],
        conditions: &[Condition],
        i: usize,
        binding: &mut Binding,
        visit: &mut dyn FnMut(&mut Binding) -> bool,
    ) -> bool {
        let Some(condition) = conditions.get(i) else {
            return visit(binding);
        };
        let value = |binding: &Binding, t: &Term| match *t {
            Term::Var(s) => binding[s],
            Term::Constant(c) => Some(self.n_objects + c),
        };
        match condition {
            Condition::Fact(atom) => {
                let unbound = atom.args.iter().find_map(|t| match *t {
                    Term::Var(s) if binding[s].is_none() => Some(s),
                    _ => None,
                });
                let only = unbound.filter(|&slot| {
                    atom.args.iter().all(|t| matches!(*t, Term::Var(s) if s == slot) || !is_unbound(binding, t))
                });
                match (unbound, only) {
                    (Some(slot), Some(_)) => {
                        // One variable left: walk its facts' bits with a stride instead of
                        // trying each value through the condition again.
                        let universe = self.kinds.len();
                        let (mut base, mut stride, mut place) = (self.offsets[atom.predicate], 0, 1);
                        for t in &atom.args {
                            match *t {
                                Term::Var(s) if s == slot => stride += place,
                                Term::Var(s) => base += place * binding[s].unwrap_or(0),
                                Term::Constant(c) => base += place * (self.n_objects + c),
                            }
                            place *= universe;
                        }
                        for u in 0..universe {
                            if !state.get(base + u * stride) {
                                continue;
                            }
                            binding[slot] = Some(u);
                            if !self.solve(state, relations, conditions, i + 1, binding, visit) {
                                binding[slot] = None;
                                return false;
                            }
                        }
                        binding[slot] = None;
                        true
                    }
                    (Some(slot), None) => {
                        // Every element, removed objects too: a fact that still names one
                        // (something standing at its spot) is a fact like any other.
                        for u in 0..self.kinds.len() {
                            binding[slot] = Some(u);
                            // The same condition again: it may have a second unbound argument.
                            let go_on = self.solve(state, relations, conditions, i, binding, visit);
                            if !go_on {
                                binding[slot] = None;
                                return false;
                            }
                        }
                        binding[slot] = None;
                        true
                    }
                    (None, _) => {
                        if self.atom_holds(state, atom, binding) {
                            self.solve(state, relations, conditions, i + 1, binding, visit)
                        } else {
                            true
                        }
                    }
                }
            }
            Condition::Kind(t, kind) => match (t, value(binding, t)) {
                (Term::Var(slot), None) => {
                    for u in 0..self.kinds.len() {
                        if self.kinds[u] != *kind || (u < self.n_objects && !state.get(u)) {
                            continue;
                        }
                        binding[*slot] = Some(u);
                        if !self.solve(state, relations, conditions, i + 1, binding, visit) {
                            binding[*slot] = None;
                            return false;
                        }
                    }
                    binding[*slot] = None;
                    true
                }
                // A removed object is of no kind any more, whichever way it was bound.
                (_, Some(u)) if self.kinds[u] == *kind && (u >= self.n_objects || state.get(u)) => {
                    self.solve(state, relations, conditions, i + 1, binding, visit)
                }
                _ => true,
            },
            Condition::Relation(t, v) => match value(binding, t) {
                Some(u) if relations.get(u).copied().flatten() == Some(*v) => {
                    self.solve(state, relations, conditions, i + 1, binding, visit)
                }
                _ => true,
            },
            Condition::Distinct(a, b) => match (value(binding, a), value(binding, b)) {
                (Some(x), Some(y)) if x != y => self.solve(state, relations, conditions, i + 1, binding, visit),
                _ => true,
            },
            Condition::Not(inner) => {
                if self.exists(state, relations, std::slice::from_ref(inner), binding) {
                    true
                } else {
                    self.solve(state, relations, conditions, i + 1, binding, visit)
                }
            }
        }
    }

    fn atom_holds(&self, state: &FactState, atom: &Atom, binding: &Binding) -> bool {
        match self.ground(atom, binding) {
            Some(bit) => state.get(bit),
            None => false,
        }
    }

    /// The bit of an atom whose arguments are all bound.
    fn ground(&self, atom: &Atom, binding: &Binding) -> Option<usize> {
        let universe = self.kinds.len();
        let mut index = 0;
        for t in atom.args.iter().rev() {
            let u = match *t {
                Term::Var(s) => binding[s]?,
                Term::Constant(c) => self.n_objects + c,
            };
            index = index * universe + u;
        }
        Some(self.offsets[atom.predicate] + index)
    }

    fn effects(
        &self,
        state: &FactState,
        relations: &[Option<u8>],
        effects: &[Effect],
        binding: &mut Binding,
        change: &mut Change,
    ) {
        for effect in effects {
            match effect {
                Effect::Add(atom) => change.add.extend(self.ground(atom, binding)),
                Effect::Delete(atom) => change.delete.extend(self.ground(atom, binding)),
                Effect::Remove(Term::Var(s)) => change.remove.extend(binding[*s].filter(|&u| u < self.n_objects)),
                // The checker lets no constant be removed: constants are part of every world.
                Effect::Remove(Term::Constant(_)) => {}
                Effect::When { conditions, then, otherwise } => {
                    let branch = if self.exists(state, relations, conditions, binding) { then } else { otherwise };
                    self.effects(state, relations, branch, binding, change);
                }
            }
        }
    }

    /// The state after a change: deletions, then additions (an effect that adds wins, as
    /// in PDDL), then removals. A removal deletes no fact: the effects that remove an object
    /// say what else ends with it (the household's drop deletes `held`), and a fact that
    /// names it as a place (a thing standing at a binned object's spot) keeps its meaning.
    fn changed(&self, state: &FactState, change: &Change) -> FactState {
        let mut next = state.clone();
        for &bit in &change.delete {
            next.set(bit, false);
        }
        for &bit in &change.add {
            next.set(bit, true);
        }
        for &object in &change.remove {
            next.set(object, false);
        }
        next
    }
}

fn is_unbound(binding: &Binding, t: &Term) -> bool {
    matches!(*t, Term::Var(s) if binding[s].is_none())
}

/// What one grounded action changes, collected before any of it is applied.
#[derive(Debug, Default)]
struct Change {
    add: Vec<usize>,
    delete: Vec<usize>,
    remove: Vec<usize>,
}

#[cfg(test)]
mod tests {
    use std::collections::{BTreeMap, BTreeSet};

    use super::*;

    const KITCHEN_JSON: &str = include_str!("../../domains/kitchen.json");

    /// Cup on the table beside the agent; a cupboard and a shelf elsewhere.
    fn kitchen() -> (GroundWorld, FactState) {
        let domain = Arc::new(Domain::parse(KITCHEN_JSON).expect("the kitchen file is valid"));
        // Cup 0, Cupboard 1, Shelf 2, Table 3; the floor is 4.
        let world = GroundWorld::new(domain, &["item", "container", "surface", "surface"]).expect("kitchen kinds");
        let start = world
            .state(&[
                ("at", vec![0, 3]),
                ("on", vec![0, 3]),
                ("at", vec![1, 1]),
                ("at", vec![2, 2]),
                ("at", vec![3, 3]),
                ("agent-at", vec![3]),
            ])
            .expect("facts of the kitchen");
        (world, start)
    }

    fn side(world: &GroundWorld, names: &[&str]) -> Vec<(ActionId, f64)> {
        names
            .iter()
            .map(|n| {
                let id = world.domain().action(n).expect("declared");
                (id, world.domain().actions[id].cost)
            })
            .collect()
    }

    fn names(world: &GroundWorld, out: &[(GroundAction, FactState, f64)]) -> BTreeSet<String> {
        out.iter().map(|(a, _, _)| format!("{}{:?}", world.domain().actions[a.action].name, a.args)).collect()
    }

    /// The cheapest cost from `start` to a state where `goal` holds, by uniform-cost search.
    fn cheapest(
        world: &GroundWorld,
        actions: &[(ActionId, f64)],
        start: &FactState,
        goal: impl Fn(&FactState) -> bool,
    ) -> Option<f64> {
        let mut frontier: BTreeMap<(u64, FactState), ()> = BTreeMap::from([((0, start.clone()), ())]);
        let mut done = BTreeSet::new();
        let mut out = Vec::new();
        while let Some(((cost, state), ())) = frontier.pop_first() {
            if goal(&state) {
                return Some(cost as f64 / 1000.0);
            }
            if !done.insert(state.clone()) {
                continue;
            }
            out.clear();
            world.successors(actions, &state, &mut out);
            for (_, next, c) in out.drain(..) {
                frontier.insert((cost + (c * 1000.0) as u64, next), ());
            }
        }
        None
    }

    #[test]
    fn a_removed_object_is_of_no_kind_whichever_condition_binds_it() {
        let file = |require: serde_json::Value| {
            serde_json::json!({
                "domain": "bins",
                "kinds": [{"name": "thing"}],
                "predicates": [{"name": "p", "arity": 1}],
                "agent_relation": {"values": ["AWAY"], "rules": [{"value": "AWAY"}]},
                "actions": [
                    {"name": "trash", "parameters": [{"name": "?x"}], "cost": 1, "effects": [{"remove": "?x"}]},
                    {"name": "look", "cost": 1, "require": require, "effects": [{"add": ["p", "?y"]}]}
                ],
                "imitator": ["trash", "look"],
                "demonstrator": ["trash", "look"]
            })
            .to_string()
        };
        for require in [
            serde_json::json!([{"fact": ["p", "?y"]}, {"kind": ["?y", "thing"]}]),
            serde_json::json!([{"kind": ["?y", "thing"]}, {"fact": ["p", "?y"]}]),
        ] {
            let domain = Arc::new(Domain::parse(&file(require.clone())).expect("valid"));
            let world = GroundWorld::new(domain, &["thing"]).expect("a world");
            let start = world.state(&[("p", vec![0])]).expect("facts");
            let mut out = Vec::new();
            world.successors(&[(0, 1.0)], &start, &mut out);
            let (_, removed, _) = out.pop().expect("trash applies");
            out.clear();
            world.successors(&[(1, 1.0)], &removed, &mut out);
            assert!(out.is_empty(), "{require}: look applies to a removed object");
        }
    }

    #[test]
    fn in_the_kitchen_the_demonstrator_slides_what_the_imitator_must_pick_and_place() {
        let (world, start) = kitchen();
        let domain = world.domain();
        let imitator = side(&world, &["move", "pick", "place-in", "place-on"]);
        let demonstrator = side(&world, &["move", "slide-into", "slide-onto"]);
        let into = domain.predicates.iter().position(|p| p.name == "in").expect("in");
        assert!(domain.predicates[into].observed);

        let mut out = Vec::new();
        world.successors(&demonstrator, &start, &mut out);
        // Cup 0 slides into the cupboard 1 or onto the shelf 2, not onto the table 3 it
        // stands on (a slide's target is AWAY); or the agent walks.
        assert_eq!(
            names(&world, &out),
            ["move[1]", "move[2]", "slide-into[0, 1]", "slide-onto[0, 2]"].map(String::from).into()
        );
        let (_, slid, _) = out.iter().find(|(a, _, _)| domain.actions[a.action].name == "slide-into").expect("a slide");
        assert!(world.holds(slid, into, &[0, 1]));
        let next = domain.relation_value("NEXT").expect("NEXT");
        let away = domain.relation_value("AWAY").expect("AWAY");
        assert_eq!(world.relations(slid), [Some(next), Some(next), Some(away), Some(away)]);

        // The imitator cannot slide: it picks the cup up (4), walks (6) and places it (5).
        out.clear();
        world.successors(&imitator, &start, &mut out);
        assert_eq!(names(&world, &out), ["move[1]", "move[2]", "pick[0]"].map(String::from).into());
        let cost = cheapest(&world, &imitator, &start, |s| world.holds(s, into, &[0, 1]));
        assert_eq!(cost, Some(15.0));
        // In the cupboard it is no longer on the table.
        let on = domain.predicates.iter().position(|p| p.name == "on").expect("on");
        let reached =
            cheapest(&world, &imitator, &start, |s| world.holds(s, into, &[0, 1]) && world.holds(s, on, &[0, 3]));
        assert_eq!(reached, None);
    }
}
