//! Keeps `openapi/openapi.json` in step with the router: the document must describe exactly
//! the routes of [`imitate::server::ROUTES`] (no more, no fewer), require the bearer token on
//! exactly the write routes, and give every operation a 4xx response with the API's one error
//! body. The shapes of the responses themselves are checked against the running server by
//! `scripts/schemathesis`.

use std::collections::BTreeSet;

use imitate::learning::LearningConfig;
use imitate::server::ROUTES;
use imitate::service::Limits;
use imitate::service::ranges::{self, Range};
use serde_json::Value;

const METHODS: [&str; 8] = ["get", "put", "post", "delete", "options", "head", "patch", "trace"];
const ERROR_SCHEMA: &str = "#/components/schemas/Error";

fn document() -> Value {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/openapi/openapi.json");
    let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("cannot read {path}: {e}"));
    serde_json::from_str(&text).unwrap_or_else(|e| panic!("{path} is not valid JSON: {e}"))
}

/// Every operation of the document: (METHOD, path, operation object).
fn operations(doc: &Value) -> Vec<(String, String, &Value)> {
    let paths = doc["paths"].as_object().expect("the document has a `paths` object");
    let mut out = Vec::new();
    for (path, item) in paths {
        let item = item.as_object().unwrap_or_else(|| panic!("paths[{path}] is not an object"));
        for method in METHODS {
            if let Some(operation) = item.get(method) {
                out.push((method.to_uppercase(), path.clone(), operation));
            }
        }
    }
    out
}

/// Follows a local `$ref` (`#/a/b`) once, if the value is one.
fn resolve<'a>(doc: &'a Value, value: &'a Value) -> &'a Value {
    match value.get("$ref").and_then(Value::as_str) {
        Some(reference) => {
            let pointer = reference.strip_prefix('#').unwrap_or_else(|| panic!("non-local $ref {reference}"));
            doc.pointer(pointer).unwrap_or_else(|| panic!("$ref {reference} points at nothing"))
        }
        None => value,
    }
}

fn route_label(method: &str, path: &str) -> String {
    format!("{method} {path}")
}

#[test]
fn the_document_is_openapi_3_1_0() {
    let doc = document();
    assert_eq!(doc["openapi"], "3.1.0", "openapi/openapi.json must declare `\"openapi\": \"3.1.0\"`");
    let description = doc["info"]["description"].as_str().unwrap_or("");
    assert!(!description.is_empty(), "info.description should explain authentication and the error format");
}

#[test]
fn the_document_describes_exactly_the_routes() {
    let doc = document();
    let documented: BTreeSet<String> = operations(&doc).iter().map(|(m, p, _)| route_label(m, p)).collect();
    let routed: BTreeSet<String> = ROUTES.iter().map(|r| route_label(r.method, r.path)).collect();
    assert_eq!(routed.len(), ROUTES.len(), "ROUTES lists a route twice");
    let missing: Vec<&String> = routed.difference(&documented).collect();
    let extra: Vec<&String> = documented.difference(&routed).collect();
    assert!(
        missing.is_empty() && extra.is_empty(),
        "openapi/openapi.json and imitate::server::ROUTES disagree.\n  \
         routes missing from the document: {missing:?}\n  \
         operations in the document that are not routes: {extra:?}"
    );
}

#[test]
fn exactly_the_write_routes_need_the_bearer_token() {
    let doc = document();
    let scheme = &doc["components"]["securitySchemes"]["bearerAuth"];
    assert_eq!(
        (scheme["type"].as_str(), scheme["scheme"].as_str()),
        (Some("http"), Some("bearer")),
        "components.securitySchemes.bearerAuth must be an http bearer scheme"
    );
    let mut wrong = Vec::new();
    for route in ROUTES {
        let label = route_label(route.method, route.path);
        let Some(operation) = doc["paths"][route.path].get(route.method.to_lowercase()) else {
            continue; // reported by the_document_describes_exactly_the_routes
        };
        let Some(security) = operation.get("security").and_then(Value::as_array) else {
            wrong.push(format!("{label}: no `security` array (give `[]` for a read route)"));
            continue;
        };
        let shown = Value::Array(security.clone());
        if route.write {
            // Each alternative must name bearerAuth; an empty alternative `{}` would make it optional.
            let requires_token =
                !security.is_empty() && security.iter().all(|requirement| requirement.get("bearerAuth").is_some());
            if !requires_token {
                wrong.push(format!("{label}: a write route, so `security` must require bearerAuth, not {shown}"));
            }
            if operation["responses"].get("401").is_none() {
                wrong.push(format!("{label}: a write route, so it must list its 401 response"));
            }
        } else if !security.is_empty() {
            wrong.push(format!("{label}: a read route, so `security` must be `[]`, not {shown}"));
        }
    }
    assert!(wrong.is_empty(), "security requirements disagree with ROUTES:\n  {}", wrong.join("\n  "));
}

#[test]
fn every_operation_lists_a_4xx_with_the_error_body() {
    let doc = document();
    let mut wrong = Vec::new();
    for (method, path, operation) in operations(&doc) {
        let label = route_label(&method, &path);
        let Some(responses) = operation["responses"].as_object() else {
            wrong.push(format!("{label}: no `responses` object"));
            continue;
        };
        let mut client_errors = 0;
        for (status, response) in responses.iter().filter(|(status, _)| status.starts_with('4')) {
            client_errors += 1;
            let response = resolve(&doc, response);
            let schema = &response["content"]["application/json"]["schema"];
            if schema["$ref"].as_str() != Some(ERROR_SCHEMA) {
                wrong.push(format!("{label}: response {status} must be application/json with schema {ERROR_SCHEMA}"));
            }
        }
        if client_errors == 0 {
            wrong.push(format!("{label}: lists no 4xx response"));
        }
    }
    assert!(wrong.is_empty(), "error responses:\n  {}", wrong.join("\n  "));
}

#[test]
fn path_parameters_are_declared_and_every_ref_resolves() {
    let doc = document();
    let mut wrong = Vec::new();
    for (method, path, operation) in operations(&doc) {
        let label = route_label(&method, &path);
        let in_template: BTreeSet<&str> =
            path.split('/').filter_map(|s| s.strip_prefix('{').and_then(|s| s.strip_suffix('}'))).collect();
        let declared: BTreeSet<&str> = operation["parameters"]
            .as_array()
            .map(|ps| {
                ps.iter()
                    .map(|p| resolve(&doc, p))
                    .filter(|p| p["in"] == "path")
                    .filter_map(|p| p["name"].as_str())
                    .collect()
            })
            .unwrap_or_default();
        if in_template != declared {
            wrong.push(format!("{label}: path parameters {in_template:?} but declares {declared:?}"));
        }
    }
    let mut stack = vec![&doc];
    while let Some(value) = stack.pop() {
        match value {
            Value::Object(map) => {
                if let Some(reference) = map.get("$ref").and_then(Value::as_str) {
                    let found = reference.strip_prefix('#').and_then(|p| doc.pointer(p)).is_some();
                    if !found {
                        wrong.push(format!("$ref {reference} does not resolve"));
                    }
                }
                stack.extend(map.values());
            }
            Value::Array(items) => stack.extend(items),
            _ => {}
        }
    }
    assert!(wrong.is_empty(), "parameters and references:\n  {}", wrong.join("\n  "));
}

#[test]
fn write_routes_take_a_closed_json_body() {
    // The request structs are `deny_unknown_fields`: the document must refuse unknown fields too.
    let doc = document();
    let mut wrong = Vec::new();
    for route in ROUTES.iter().filter(|r| r.write) {
        let label = route_label(route.method, route.path);
        let Some(operation) = doc["paths"][route.path].get(route.method.to_lowercase()) else {
            continue; // reported by the_document_describes_exactly_the_routes
        };
        let body = resolve(&doc, &operation["requestBody"]);
        let schema = resolve(&doc, &body["content"]["application/json"]["schema"]);
        if body["required"] != true {
            wrong.push(format!("{label}: the request body must be `required: true`"));
        }
        // A body of several shapes (a catalog task or a task of one's own) is a `oneOf`,
        // each of whose variants is closed.
        let variants: Vec<&Value> = match schema["oneOf"].as_array() {
            Some(variants) => variants.iter().map(|v| resolve(&doc, v)).collect(),
            None => vec![schema],
        };
        if variants.iter().any(|v| v["type"] != "object" || v["additionalProperties"] != false) {
            wrong.push(format!(
                "{label}: the JSON body schema must be an object with `additionalProperties: false` \
                 (or a `oneOf` of such objects)"
            ));
        }
    }
    assert!(wrong.is_empty(), "request bodies:\n  {}", wrong.join("\n  "));
}

#[test]
fn the_learning_configuration_schemas_list_every_field_with_its_real_default() {
    let doc = document();
    let defaults = serde_json::to_value(imitate::learning::LearningConfig::default()).expect("serialisable");
    let fields: BTreeSet<&str> = defaults.as_object().expect("an object").keys().map(String::as_str).collect();
    for schema in ["LearningConfig", "LearningConfigInput"] {
        let properties = doc["components"]["schemas"][schema]["properties"].as_object().expect("properties");
        let documented: BTreeSet<&str> = properties.keys().map(String::as_str).collect();
        assert_eq!(documented, fields, "{schema} must describe exactly the configuration's fields");
    }
    let required: BTreeSet<&str> = doc["components"]["schemas"]["LearningConfig"]["required"]
        .as_array()
        .expect("a required list")
        .iter()
        .map(|v| v.as_str().expect("a field name"))
        .collect();
    assert_eq!(required, fields, "a stored configuration always has every field");
    let input = doc["components"]["schemas"]["LearningConfigInput"]["properties"].as_object().expect("properties");
    for (name, property) in input {
        // The vocabulary's default is a list of attributes, described in words instead.
        if name == "vocabulary" {
            continue;
        }
        let documented = property.get("default").unwrap_or_else(|| panic!("LearningConfigInput.{name} has no default"));
        let actual = &defaults[name];
        let same = match (documented.as_f64(), actual.as_f64()) {
            (Some(a), Some(b)) => (a - b).abs() < 1e-12,
            _ => documented == actual,
        };
        assert!(same, "LearningConfigInput.{name}: the document says {documented}, the default is {actual}");
    }
}

/// A bound and whether it is exclusive.
type Bound = Option<(f64, bool)>;

/// The bounds a JSON Schema property states: (minimum, maximum).
fn bounds(property: &Value) -> (Bound, Bound) {
    let bound = |inclusive: &str, exclusive: &str| match (property[inclusive].as_f64(), property[exclusive].as_f64()) {
        (Some(v), None) => Some((v, false)),
        (None, Some(v)) => Some((v, true)),
        _ => None,
    };
    (bound("minimum", "exclusiveMinimum"), bound("maximum", "exclusiveMaximum"))
}

fn documents(property: &Value, range: &Range) -> bool {
    bounds(property) == (Some((range.min, range.min_exclusive)), Some((range.max, range.max_exclusive)))
}

#[test]
fn every_numeric_setting_documents_the_range_the_server_checks() {
    let doc = document();
    let schemas = &doc["components"]["schemas"];
    let mut wrong = Vec::new();
    let input = schemas["LearningConfigInput"]["properties"].as_object().expect("properties");
    let settings = ranges::learning_settings(&LearningConfig::default(), &Limits::default());
    // A setting of a nested object (`input.cap`) is a property of that object's schema.
    let property_of = |name: &str| {
        let mut parts = name.split('.');
        let first = parts.next().unwrap_or_default();
        parts.fold(input.get(first).cloned().unwrap_or(Value::Null), |p, part| p["properties"][part].clone())
    };
    for setting in &settings {
        let property = &property_of(setting.name);
        if !documents(property, &setting.range) {
            wrong.push(format!(
                "LearningConfigInput.{}: {:?}, the server checks {}",
                setting.name,
                bounds(property),
                setting.range
            ));
        }
    }
    let mut properties: Vec<(String, Value)> = input.iter().map(|(n, p)| (n.clone(), p.clone())).collect();
    while let Some((name, property)) = properties.pop() {
        if let Some(nested) = property["properties"].as_object() {
            properties.extend(nested.iter().map(|(n, p)| (format!("{name}.{n}"), p.clone())));
        }
        let numeric = property["type"] == "number" || property["type"] == "integer";
        if numeric && !settings.iter().any(|s| s.name == name) {
            wrong.push(format!("LearningConfigInput.{name} is numeric but the server checks no range for it"));
        }
    }
    let actions = schemas["AgentSpec"]["properties"]["actions"]["properties"].as_object().expect("the action kinds");
    for (kind, property) in actions {
        if !documents(property, &ranges::ACTION_COST) {
            wrong.push(format!(
                "AgentSpec.actions.{kind}: {:?}, the server checks {}",
                bounds(property),
                ranges::ACTION_COST
            ));
        }
    }
    let rules = schemas["ScoreRule"]["oneOf"].as_array().expect("the rules");
    for (rule, credit) in [(0, "per_state"), (1, "per_piece"), (2, "full")] {
        let property = &rules[rule]["properties"][credit];
        if !documents(property, &ranges::SCORE_CREDIT) {
            wrong.push(format!(
                "ScoreRule.{credit}: {:?}, the server checks {}",
                bounds(property),
                ranges::SCORE_CREDIT
            ));
        }
    }
    let harm = &schemas["RewardSpec"]["properties"]["harm_penalty"];
    if !documents(harm, &ranges::HARM_PENALTY) {
        wrong.push(format!("RewardSpec.harm_penalty: {:?}, the server checks {}", bounds(harm), ranges::HARM_PENALTY));
    }
    assert!(wrong.is_empty(), "ranges:\n  {}", wrong.join("\n  "));
}

#[test]
fn the_domain_file_schema_is_the_one_of_openapi_domain_schema_json_but_for_what_nests() {
    // `POST /v1/domains` takes what `imitate domain check` reads: the document carries
    // `openapi/domain.schema.json` with its `$defs` as components `DomainFile_*`.
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/openapi/domain.schema.json");
    let mut schema: Value = serde_json::from_str(&std::fs::read_to_string(path).expect("read")).expect("JSON");
    fn refs_as_components(value: &mut Value) {
        match value {
            Value::Object(map) => {
                for (key, v) in map.iter_mut() {
                    match v.as_str().and_then(|s| s.strip_prefix("#/$defs/")) {
                        Some(name) if key == "$ref" => {
                            *v = Value::from(format!("#/components/schemas/DomainFile_{name}"))
                        }
                        _ => refs_as_components(v),
                    }
                }
            }
            Value::Array(items) => items.iter_mut().for_each(refs_as_components),
            _ => {}
        }
    }
    refs_as_components(&mut schema);
    let object = schema.as_object_mut().expect("an object");
    let defs = object.remove("$defs").expect("$defs");
    for key in ["$schema", "$id", "title"] {
        object.remove(key);
    }
    let doc = document();
    let components = &doc["components"]["schemas"];
    assert_eq!(components["DomainFile"], schema, "components.schemas.DomainFile");
    for (name, def) in defs.as_object().expect("$defs is an object") {
        let component = &components[format!("DomainFile_{name}")];
        if ["condition", "effect"].contains(&name.as_str()) {
            // They nest, which the Python client's generator cannot follow: the document
            // says they are single-key objects and leaves their inside to the schema file.
            assert_eq!(component["type"], "object", "DomainFile_{name}");
            assert!(component["description"].as_str().is_some_and(|d| d.contains("domain.schema.json")));
        } else {
            assert_eq!(component, def, "components.schemas.DomainFile_{name}");
        }
    }
}
