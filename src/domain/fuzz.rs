//! Fuzzed domain files: whatever a user sends, the checker answers (a domain or a refusal)
//! without panicking, and whatever it accepts, the interpreter runs without panicking over
//! small worlds. Seeded, so a failure is reproduced by its seed.

use std::collections::{BTreeSet, VecDeque};

use rand::{Rng, RngExt, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde_json::{Value, json};

use super::{Domain, GroundWorld, HOUSEHOLD_JSON};

/// How many states of each accepted domain's world are explored.
const STATES: usize = 200;

/// Explores up to [`STATES`] states of a world of `domain` with random objects and facts;
/// returns how many were explored.
fn explore(domain: &Domain, rng: &mut impl Rng) -> usize {
    let observed: Vec<&str> = domain.kinds.iter().filter(|k| k.observed).map(|k| k.name.as_str()).collect();
    let n = rng.random_range(1..=4);
    let kinds: Vec<&str> = (0..n).map(|_| observed[rng.random_range(0..observed.len())]).collect();
    let world = GroundWorld::new(std::sync::Arc::new(domain.clone()), &kinds).expect("observed kinds ground");
    let universe = n + domain.constants.len();
    let mut facts = Vec::new();
    for p in &domain.predicates {
        for _ in 0..rng.random_range(0..4) {
            facts.push((p.name.as_str(), (0..p.arity).map(|_| rng.random_range(0..universe)).collect::<Vec<_>>()));
        }
    }
    let start = world.state(&facts).expect("facts over the universe");
    let actions: Vec<(usize, f64)> = domain.demonstrator.iter().map(|&a| (a, domain.actions[a].cost)).collect();
    let mut seen = BTreeSet::from([start.clone()]);
    let mut queue = VecDeque::from([start]);
    let mut out = Vec::new();
    let mut explored = 0;
    while let Some(state) = queue.pop_front() {
        if explored == STATES {
            break;
        }
        explored += 1;
        let relations = world.relations(&state);
        assert_eq!(relations.len(), n);
        out.clear();
        world.successors(&actions, &state, &mut out);
        for (action, next, _) in out.drain(..) {
            assert_eq!(action.args.len(), domain.actions[action.action].parameters.len());
            if seen.insert(next.clone()) {
                queue.push_back(next);
            }
        }
    }
    explored
}

#[test]
fn mangled_household_files_are_answered_and_what_is_accepted_runs() {
    let mut rng = ChaCha8Rng::seed_from_u64(19);
    let original = HOUSEHOLD_JSON.as_bytes();
    let (mut accepted, mut refused) = (0, 0);
    for _ in 0..3_000 {
        let mut bytes = original.to_vec();
        for _ in 0..rng.random_range(1..=3) {
            let at = rng.random_range(0..bytes.len());
            match rng.random_range(0..3) {
                0 => bytes[at] = b" \"{}[],:?-0123456789abcdefgHNAEXT"[rng.random_range(0..32)],
                1 => {
                    let end = (at + rng.random_range(1..40)).min(bytes.len());
                    bytes.drain(at..end);
                }
                _ => {
                    let end = (at + rng.random_range(1..40)).min(bytes.len());
                    let span = bytes[at..end].to_vec();
                    bytes.splice(at..at, span);
                }
            }
            if bytes.is_empty() {
                bytes.push(b'{');
            }
        }
        match Domain::parse(&String::from_utf8_lossy(&bytes)) {
            Ok(domain) => {
                accepted += 1;
                explore(&domain, &mut rng);
            }
            Err(e) => {
                refused += 1;
                assert!(!e.to_string().is_empty());
            }
        }
    }
    // Both branches must have been exercised for the test to say anything.
    assert!(accepted > 20 && refused > 1_000, "accepted {accepted}, refused {refused}");
}

/// A random domain from a small vocabulary, so that many are accepted and many refused.
fn random_domain(rng: &mut impl Rng) -> Value {
    let pick = |rng: &mut dyn FnMut(usize) -> usize, list: &[&str]| list[rng(list.len())].to_owned();
    let mut r = |n: usize| rng.random_range(0..n);
    // Mostly what is bound (the parameter ?x, the constant, ?object in rules), now and then
    // what may not be, so that both answers come often.
    let terms = ["?x", "?x", "?x", "?object", "c0", "c0", "?y", "?z", "?x", "c0", "?object", "?x", "nowhere"];
    let values = ["A", "B", "C"];
    let fact = |r: &mut dyn FnMut(usize) -> usize| {
        let (name, arity) = [("p", 1), ("q", 2), ("q", 2), ("r", 1), ("p", 1), ("q", 2), ("r", 1), ("zz", 1)][r(8)];
        let arity = if r(40) == 0 { arity + 1 } else { arity };
        let mut fact = vec![name.to_owned()];
        fact.extend((0..arity).map(|_| pick(r, &terms)));
        fact
    };
    let condition = |r: &mut dyn FnMut(usize) -> usize| -> Value {
        let c = match r(5) {
            0 | 1 => json!({"fact": fact(r)}),
            2 => json!({"relation": [pick(r, &terms), pick(r, &values)]}),
            3 => json!({"kind": [pick(r, &terms), pick(r, &["k0", "k1", "hidden", "k0", "k1", "none"])]}),
            _ => json!({"distinct": [pick(r, &terms), pick(r, &terms)]}),
        };
        if r(4) == 0 { json!({ "not": c }) } else { c }
    };
    let effect = |r: &mut dyn FnMut(usize) -> usize| -> Value {
        match r(5) {
            0 | 1 => json!({"add": fact(r)}),
            2 => json!({"delete": fact(r)}),
            3 => json!({"remove": pick(r, &terms)}),
            _ => json!({"when": {"if": [condition(r)], "then": [{"add": fact(r)}], "else": [{"delete": fact(r)}]}}),
        }
    };
    let actions: Vec<Value> = (0..1 + r(3))
        .map(|i| {
            let parameters: Vec<Value> = ["?x", "?y"][..1 + r(2)]
                .iter()
                .map(|p| if r(2) == 0 { json!({"name": p}) } else { json!({"name": p, "kinds": ["k1"]}) })
                .collect();
            let cost = [1.0, 0.0, 2.5, 1.0, 3.0, 1.0, 0.5, 2.0, -1.0][r(9)];
            let require: Vec<Value> = (0..r(4)).map(|_| condition(&mut r)).collect();
            let effects: Vec<Value> = (0..1 + r(3)).map(|_| effect(&mut r)).collect();
            json!({"name": format!("a{i}"), "parameters": parameters, "cost": cost, "require": require, "effects": effects})
        })
        .collect();
    let names: Vec<String> = (0..actions.len()).map(|i| format!("a{i}")).collect();
    let mut rules: Vec<Value> =
        (0..r(3)).map(|_| json!({"value": pick(&mut r, &values), "when": [condition(&mut r)]})).collect();
    if r(10) > 0 {
        rules.push(json!({"value": pick(&mut r, &values)}));
    }
    json!({
        "domain": "fuzz",
        "kinds": [{"name": "k0"}, {"name": "k1"}, {"name": "hidden", "observed": false}],
        "constants": [{"name": "c0", "kind": "hidden"}],
        "predicates": [{"name": "p", "arity": 1}, {"name": "q", "arity": 2}, {"name": "r", "arity": 1, "observed": true}],
        "agent_relation": {"values": values, "rules": rules},
        "actions": actions,
        "imitator": [names[0].clone()],
        "demonstrator": names,
    })
}

#[test]
fn random_domains_are_answered_and_what_is_accepted_runs() {
    let mut rng = ChaCha8Rng::seed_from_u64(1919);
    let (mut accepted, mut refused, mut explored) = (0, 0, 0);
    for _ in 0..10_000 {
        let file = random_domain(&mut rng);
        match Domain::parse(&file.to_string()) {
            Ok(domain) => {
                accepted += 1;
                explored += explore(&domain, &mut rng);
            }
            Err(_) => refused += 1,
        }
    }
    assert!(accepted > 150 && refused > 1_000 && explored > accepted, "{accepted} / {refused} / {explored}");
}
