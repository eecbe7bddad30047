//! The server at the level of HTTP connections, over real TCP on a random loopback port with
//! requests written by hand: timeouts on request heads and idle keep-alive connections, what
//! a 401 says and does to the connection, and the `Host` check of a server without a token.

mod common;

use std::time::Duration;

use common::raw::{Connection, Response};
use common::service::{TOKEN, TestServer, spawn, spawn_with};
use serde_json::json;

/// Runs blocking socket code beside the in-process server.
async fn blocking<T: Send + 'static>(f: impl FnOnce() -> T + Send + 'static) -> T {
    tokio::task::spawn_blocking(f).await.expect("the client code ran")
}

/// A server with these connection timeouts.
async fn with_timeouts(header_read: Duration, idle: Duration) -> TestServer {
    spawn_with(1, |config| {
        config.header_read_timeout = header_read;
        config.idle_timeout = idle;
    })
    .await
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_client_that_sends_its_request_head_slowly_is_disconnected() {
    let server = with_timeouts(Duration::from_secs(1), Duration::from_secs(60)).await;
    let addr = server.addr();
    let (closed, sent) = blocking(move || {
        let mut c = Connection::open(&addr);
        assert!(c.send(format!("GET /healthz HTTP/1.1\r\nHost: {addr}\r\nX-Slow: ").as_bytes()));
        // One byte every 200 ms: each arrives well within any read timeout, but the head
        // never ends. 100 bytes take 20 s, far beyond the 1 s allowed for the whole head.
        for sent in 0..100 {
            std::thread::sleep(Duration::from_millis(200));
            if !c.send(b"a") || c.is_closed() {
                return (true, sent);
            }
        }
        (false, 100)
    })
    .await;
    assert!(closed, "the connection is still open after {sent} bytes of an unfinished request head");
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn an_idle_keep_alive_connection_is_closed() {
    let server = with_timeouts(Duration::from_secs(30), Duration::from_secs(1)).await;
    let addr = server.addr();
    blocking(move || {
        let mut c = Connection::open(&addr);
        let answer = c.request(&format!("GET /healthz HTTP/1.1\r\nHost: {addr}"), "").expect("answered");
        assert_eq!(answer.status, 200);
        assert!(!answer.says_close(), "kept alive after the request: {answer:?}");
        assert!(c.closed_within(Duration::from_secs(20)), "an idle connection is still open 20 s later");
    })
    .await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn neither_timeout_cuts_a_request_in_flight() {
    let server = with_timeouts(Duration::from_secs(1), Duration::from_secs(1)).await;
    let addr = server.addr();
    blocking(move || {
        let mut c = Connection::open(&addr);
        let body = r#"{"name": "slowly sent"}"#;
        let head = format!(
            "POST /v1/learners HTTP/1.1\r\nHost: {addr}\r\nAuthorization: Bearer {TOKEN}\r\n\
             Content-Type: application/json\r\nContent-Length: {}\r\n\r\n",
            body.len()
        );
        assert!(c.send(head.as_bytes()));
        // The body takes 2.4 s, beyond both timeouts: the request is in flight all along.
        for chunk in body.as_bytes().chunks(2) {
            std::thread::sleep(Duration::from_millis(200));
            assert!(c.send(chunk), "the connection was closed while its body was arriving");
        }
        let answer = c.response(Duration::from_secs(30)).expect("answered");
        assert_eq!(answer.status, 201, "{answer:?}");
        assert_eq!(answer.json()["name"], "slowly sent");
    })
    .await;
}

/// After a response, the connection either says `Connection: close` and closes, or stays
/// usable: it answers the next request.
fn keeps_its_word(c: &mut Connection, answer: &Response, addr: &str) {
    if answer.says_close() {
        assert!(c.closed_within(Duration::from_secs(10)), "said `Connection: close` but kept the connection open");
    } else {
        let next = c.request(&format!("GET /healthz HTTP/1.1\r\nHost: {addr}"), "");
        assert_eq!(
            next.map(|r| r.status),
            Some(200),
            "the connection was dropped after {answer:?}, which did not say `Connection: close`"
        );
    }
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_401_asks_for_a_bearer_token_and_keeps_its_word_about_the_connection() {
    let server = spawn(1).await;
    let addr = server.addr();
    blocking(move || {
        let cases = [
            ("", "{}"),
            ("", ""),
            ("Authorization: Bearer wrong\r\n", "{\"name\": \"x\"}"),
            ("Authorization: Basic dXNlcjpwYXNz\r\n", ""),
            ("Authorization: Bearer\r\n", "{}"),
        ];
        for (auth, body) in cases {
            let mut c = Connection::open(&addr);
            let head = format!("POST /v1/learners HTTP/1.1\r\nHost: {addr}\r\n{auth}Content-Type: application/json");
            let answer = c.request(head.trim_end(), body).expect("answered");
            assert_eq!(answer.status, 401, "{auth:?} {body:?}: {answer:?}");
            assert_eq!(answer.json()["error"]["code"], "unauthorized", "{answer:?}");
            let challenge = answer.header("www-authenticate").unwrap_or_default();
            assert!(challenge.starts_with("Bearer"), "{auth:?}: WWW-Authenticate is {challenge:?}");
            keeps_its_word(&mut c, &answer, &addr);
        }
        // A body that follows its head a moment later, as a client streaming a large body
        // sends it: the 401 is answered before the body arrives.
        for length in [2, 200_000] {
            let mut c = Connection::open(&addr);
            let head = format!(
                "POST /v1/learners HTTP/1.1\r\nHost: {addr}\r\nContent-Type: application/json\r\n\
                 Content-Length: {length}\r\n\r\n"
            );
            assert!(c.send(head.as_bytes()));
            let answer = c.response(Duration::from_secs(30)).expect("answered before the body is sent");
            assert_eq!(answer.status, 401, "{answer:?}");
            std::thread::sleep(Duration::from_millis(100));
            let body = format!("\"{}\"", "x".repeat(length - 2));
            let _ = c.send(body.as_bytes());
            keeps_its_word(&mut c, &answer, &addr);
        }
    })
    .await;
}

#[tokio::test]
async fn the_bearer_scheme_is_matched_whatever_its_case() {
    let server = spawn(1).await;
    let c = &server.client;
    for scheme in ["Bearer", "bearer", "BEARER", "bEaReR"] {
        for separator in [" ", "  "] {
            let response = c
                .http()
                .post(format!("{}/v1/learners", c.base))
                .header("authorization", format!("{scheme}{separator}{TOKEN}"))
                .json(&json!({}))
                .send()
                .await
                .expect("answered");
            assert_eq!(response.status(), 201, "`{scheme}{separator}<token>`");
        }
    }
    let wrong = c
        .http()
        .post(format!("{}/v1/learners", c.base))
        .header("authorization", format!("Token {TOKEN}"))
        .json(&json!({}))
        .send()
        .await
        .expect("answered");
    assert_eq!(wrong.status(), 401, "another scheme with the right token");
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_tokenless_server_answers_only_requests_addressed_to_a_loopback_name() {
    let open = spawn_with(1, |config| config.token = None).await;
    let addr = open.addr();
    let port = addr.rsplit(':').next().expect("a port").to_owned();
    blocking(move || {
        let refused = [
            "attacker.example".to_owned(),
            format!("attacker.example:{port}"),
            format!("localhost.attacker.example:{port}"),
            format!("127.0.0.1.attacker.example:{port}"),
            format!("203.0.113.7:{port}"),
            "".to_owned(),
        ];
        for host in &refused {
            for (method, path, body) in [("GET", "/healthz", ""), ("POST", "/v1/learners", "{}")] {
                let mut c = Connection::open(&addr);
                let head = format!("{method} {path} HTTP/1.1\r\nHost: {host}\r\nContent-Type: application/json");
                let answer = c.request(&head, body).expect("answered");
                assert_eq!(answer.status, 421, "{method} {path} with Host {host:?}: {answer:?}");
                let error = &answer.json()["error"];
                assert_eq!(error["code"], "misdirected_request", "{answer:?}");
                assert!(error["message"].as_str().is_some_and(|m| m.contains("loopback")), "{answer:?}");
            }
        }
        let allowed = [
            "localhost".to_owned(),
            format!("localhost:{port}"),
            format!("LocalHost:{port}"),
            "127.0.0.1".to_owned(),
            format!("127.0.0.1:{port}"),
            "[::1]".to_owned(),
            format!("[::1]:{port}"),
        ];
        for host in &allowed {
            let mut c = Connection::open(&addr);
            let answer = c.request(&format!("GET /healthz HTTP/1.1\r\nHost: {host}"), "").expect("answered");
            assert_eq!(answer.status, 200, "Host {host:?}: {answer:?}");
        }
        let mut c = Connection::open(&addr);
        let created = c
            .request(
                &format!("POST /v1/learners HTTP/1.1\r\nHost: localhost:{port}\r\nContent-Type: application/json"),
                "{}",
            )
            .expect("answered");
        assert_eq!(created.status, 201, "{created:?}");
        let listed = c.request(&format!("GET /v1/learners HTTP/1.1\r\nHost: localhost:{port}"), "").expect("answered");
        assert_eq!(listed.json().as_array().map(Vec::len), Some(1), "only the loopback-addressed write was stored");
    })
    .await;

    // With a token, writes are guarded by it and any Host is served (a proxy's, a DNS name).
    let guarded = spawn(1).await;
    let addr = guarded.addr();
    blocking(move || {
        let mut c = Connection::open(&addr);
        let answer = c.request("GET /healthz HTTP/1.1\r\nHost: imitate.lab.example", "").expect("answered");
        assert_eq!(answer.status, 200, "{answer:?}");
    })
    .await;
}
