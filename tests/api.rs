//! The HTTP service over real HTTP on a random loopback port.

use imitate::server::{Application, ServerConfig};
use serde_json::Value;

/// Starts the real server on 127.0.0.1:0 and returns its base URL; it stops with the test.
async fn spawn_app() -> String {
    let app = Application::build(ServerConfig { bind: "127.0.0.1:0".parse().expect("address") }).await.expect("binds");
    let addr = app.local_addr().expect("bound");
    tokio::spawn(app.run_until(std::future::pending()));
    format!("http://{addr}")
}

#[tokio::test]
async fn healthz_answers_ok() {
    let base = spawn_app().await;
    let response = reqwest::get(format!("{base}/healthz")).await.expect("request");
    assert_eq!(response.status(), 200);
    let body: Value = response.json().await.expect("json");
    assert_eq!(body["status"], "ok");
}

#[tokio::test]
async fn the_catalog_is_served_and_unknown_ids_are_json_404s() {
    let base = spawn_app().await;
    let list: Value = reqwest::get(format!("{base}/v1/catalog")).await.expect("request").json().await.expect("json");
    assert_eq!(list.as_array().map(Vec::len), Some(52));
    let toy: Value =
        reqwest::get(format!("{base}/v1/catalog/toy-blue")).await.expect("request").json().await.expect("json");
    assert_eq!(toy["kind"], "toy-collection");
    assert_eq!(toy["demonstration"].as_array().map(Vec::len), Some(3));

    let missing = reqwest::get(format!("{base}/v1/catalog/nope")).await.expect("request");
    assert_eq!(missing.status(), 404);
    let body: Value = missing.json().await.expect("json");
    assert_eq!(body["error"]["code"], "not_found");
    let no_route = reqwest::get(format!("{base}/v2/whatever")).await.expect("request");
    assert_eq!(no_route.status(), 404);
    let body: Value = no_route.json().await.expect("json");
    assert_eq!(body["error"]["code"], "no_route");
}

#[tokio::test]
async fn a_non_loopback_address_is_refused() {
    let result = Application::build(ServerConfig { bind: "0.0.0.0:0".parse().expect("address") }).await;
    assert!(result.is_err());
}
