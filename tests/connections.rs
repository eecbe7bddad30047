//! The server at the level of HTTP connections, over real TCP on a random loopback port with
//! requests written by hand: timeouts on request heads and idle keep-alive connections, what
//! a 401 says and does to the connection, the `Host` check of a server without a token (an
//! absolute-form target, two `Host`s), the JSON error of a request hyper cannot parse, an
//! encoded body, a declared length over the limit, a demonstration that repeats a state, and
//! the request id.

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

/// A server without a token, for the checks of the `Host` a request is addressed to.
async fn tokenless() -> TestServer {
    spawn_with(1, |config| config.token = None).await
}

/// The documented error body: `{"error": {"code", "message"}}` with this code, as JSON.
fn assert_json_error(answer: &Response, status: u16, code: &str) {
    assert_eq!(answer.status, status, "{answer:?}");
    assert!(
        answer.header("content-type").is_some_and(|t| t.starts_with("application/json")),
        "not declared JSON: {answer:?}"
    );
    let error = &answer.json()["error"];
    assert_eq!(error["code"], code, "{answer:?}");
    assert!(error["message"].as_str().is_some_and(|m| !m.is_empty()), "no message: {answer:?}");
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn an_absolute_form_target_is_checked_as_a_host_is() {
    let server = tokenless().await;
    let addr = server.addr();
    let port = addr.rsplit(':').next().expect("a port").to_owned();
    blocking(move || {
        // The target names the host; RFC 9112 has the server ignore `Host` then.
        for (method, target, body) in [
            ("POST", "http://evil.example/v1/learners", "{}"),
            ("POST", &format!("http://evil.example:{port}/v1/learners"), "{}"),
            ("GET", "http://evil.example/healthz", ""),
        ] {
            let mut c = Connection::open(&addr);
            let head = format!(
                "{method} {target} HTTP/1.1\r\nHost: localhost:{port}\r\nContent-Type: application/json"
            );
            let answer = c.request(&head, body).expect("answered");
            assert_json_error(&answer, 421, "misdirected_request");
        }
        // An absolute-form target that names a loopback host is served.
        let mut c = Connection::open(&addr);
        let head = format!(
            "POST http://127.0.0.1:{port}/v1/learners HTTP/1.1\r\nHost: 127.0.0.1:{port}\r\nContent-Type: application/json"
        );
        let created = c.request(&head, "{}").expect("answered");
        assert_eq!(created.status, 201, "{created:?}");
        let listed = c.request(&format!("GET /v1/learners HTTP/1.1\r\nHost: localhost:{port}"), "").expect("answered");
        assert_eq!(listed.json().as_array().map(Vec::len), Some(1), "only the loopback-addressed write was stored");
    })
    .await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn two_host_headers_are_a_400_on_any_server() {
    let open = tokenless().await;
    let guarded = spawn(1).await;
    for addr in [open.addr(), guarded.addr()] {
        blocking(move || {
            for second in ["evil.example", "localhost"] {
                let mut c = Connection::open(&addr);
                let head = format!(
                    "POST /v1/learners HTTP/1.1\r\nHost: localhost\r\nHost: {second}\r\n\
                     Authorization: Bearer {TOKEN}\r\nContent-Type: application/json"
                );
                let answer = c.request(&head, "{}").expect("answered");
                assert_json_error(&answer, 400, "bad_host");
            }
        })
        .await;
    }
    let (status, body) = guarded.client.get("/v1/learners").await;
    assert_eq!((status, body.as_array().map(Vec::len)), (200, Some(0)), "nothing was stored");
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn requests_hyper_cannot_parse_get_the_json_error_and_a_closed_connection() {
    let server = spawn(1).await;
    let addr = server.addr();
    blocking(move || {
        let many_headers: String = (0..120).map(|i| format!("X-H{i}: v\r\n")).collect();
        let cases: Vec<(&str, String, u16, &str)> = vec![
            (
                "two Content-Lengths",
                format!(
                    "POST /v1/learners HTTP/1.1\r\nHost: {addr}\r\nContent-Length: 2\r\nContent-Length: 3\r\n\r\n{{}}"
                ),
                400,
                "bad_request",
            ),
            (
                "a negative Content-Length",
                format!("POST /v1/learners HTTP/1.1\r\nHost: {addr}\r\nContent-Length: -1\r\n\r\n"),
                400,
                "bad_request",
            ),
            ("HTTP/3.0", format!("GET /healthz HTTP/3.0\r\nHost: {addr}\r\n\r\n"), 400, "bad_request"),
            (
                "a 70 kB target",
                format!("GET /healthz?q={} HTTP/1.1\r\nHost: {addr}\r\n\r\n", "a".repeat(70_000)),
                414,
                "uri_too_long",
            ),
            (
                "120 headers",
                format!("GET /healthz HTTP/1.1\r\nHost: {addr}\r\n{many_headers}\r\n"),
                431,
                "headers_too_large",
            ),
        ];
        for (what, request, status, code) in cases {
            let mut c = Connection::open(&addr);
            assert!(c.send(request.as_bytes()), "{what}: sent");
            let answer = c.response(Duration::from_secs(10)).unwrap_or_else(|| panic!("{what}: no answer"));
            assert_json_error(&answer, status, code);
            assert!(answer.says_close(), "{what}: {answer:?}");
            assert!(c.closed_within(Duration::from_secs(5)), "{what}: the connection stayed open");
        }
        // The server still answers well-formed requests after all that.
        let mut c = Connection::open(&addr);
        let answer = c.request(&format!("GET /healthz HTTP/1.1\r\nHost: {addr}"), "").expect("answered");
        assert_eq!(answer.status, 200, "{answer:?}");
    })
    .await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn an_encoded_json_body_is_a_415() {
    let server = spawn(1).await;
    let addr = server.addr();
    blocking(move || {
        let head = |encoding: &str| {
            format!(
                "POST /v1/learners HTTP/1.1\r\nHost: {addr}\r\nAuthorization: Bearer {TOKEN}\r\n\
                 Content-Type: application/json\r\nContent-Encoding: {encoding}"
            )
        };
        for encoding in ["gzip", "br", "identity, gzip", "deflate"] {
            let mut c = Connection::open(&addr);
            let answer = c.request(&head(encoding), "{}").expect("answered");
            assert_json_error(&answer, 415, "unsupported_encoding");
            assert_eq!(answer.header("accept-encoding"), Some("identity"), "{answer:?}");
            keeps_its_word(&mut c, &answer, &addr);
        }
        // `identity` is no coding at all.
        let mut c = Connection::open(&addr);
        let answer = c.request(&head("identity"), "{}").expect("answered");
        assert_eq!(answer.status, 201, "{answer:?}");
    })
    .await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_declared_length_over_the_limit_is_refused_at_once() {
    let server = spawn(1).await;
    let addr = server.addr();
    blocking(move || {
        for length in [(1 << 20) + 1, 10_000_000_000u64] {
            let mut c = Connection::open(&addr);
            let head = format!(
                "POST /v1/learners HTTP/1.1\r\nHost: {addr}\r\nAuthorization: Bearer {TOKEN}\r\n\
                 Content-Type: application/json\r\nContent-Length: {length}\r\n\r\n"
            );
            assert!(c.send(head.as_bytes()));
            // Without the check the server waits for the body until its 60 s request limit.
            let started = std::time::Instant::now();
            let answer = c.response(Duration::from_secs(5)).expect("answered before any of the body is sent");
            assert!(started.elapsed() < Duration::from_secs(5));
            assert_json_error(&answer, 413, "too_large");
            assert!(answer.says_close(), "{answer:?}");
            assert!(c.closed_within(Duration::from_secs(5)), "the connection stayed open");
        }
        // At the limit exactly, the body is read (and then judged on its content).
        let mut c = Connection::open(&addr);
        let body = format!("{{\"name\": \"{}\"}}", "x".repeat((1 << 20) - 12));
        assert_eq!(body.len(), 1 << 20);
        let head = format!(
            "POST /v1/learners HTTP/1.1\r\nHost: {addr}\r\nAuthorization: Bearer {TOKEN}\r\nContent-Type: application/json"
        );
        let answer = c.request(&head, &body).expect("answered");
        assert_ne!(answer.status, 413, "{answer:?}");
    })
    .await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_demonstration_that_repeats_a_state_is_refused_with_that_reason() {
    let server = spawn(1).await;
    let addr = server.addr();
    blocking(move || {
        let task = |states: &str| {
            format!(
                r#"{{"task": {{"id": "cup",
                  "demonstration": {{"observed": {{"objects": [{{"name": "Cup", "features": {{"color": "RED"}}}}],
                                                  "states": {states}}}}},
                  "environment": {{"objects": [{{"name": "Cup", "features": {{"color": "RED"}}, "mobility": "carriable"}}]}},
                  "reward": {{"score": {{"rule": "state-match", "per_state": 20}}}}}}}}"#
            )
        };
        let head = format!(
            "POST /v1/tasks HTTP/1.1\r\nHost: {addr}\r\nAuthorization: Bearer {TOKEN}\r\nContent-Type: application/json"
        );
        let mut c = Connection::open(&addr);
        for (states, first) in [
            (r#"[{"Cup": "AWAY"}, {"Cup": "NEXT"}, {"Cup": "NEXT"}]"#, 1),
            (r#"[{"Cup": "AWAY"}, {"Cup": "AWAY"}, {"Cup": "NEXT"}]"#, 0),
        ] {
            let answer = c.request(&head, &task(states)).expect("answered");
            assert_json_error(&answer, 422, "invalid");
            let message = answer.json()["error"]["message"].as_str().unwrap_or_default().to_owned();
            assert!(
                message.contains(&format!("observed states {first} and {} ", first + 1)) && message.contains("the same"),
                "{message}"
            );
            assert!(!message.contains("lacks actions"), "{message}");
        }
        let answer = c.request(&head, &task(r#"[{"Cup": "AWAY"}, {"Cup": "NEXT"}]"#)).expect("answered");
        assert_eq!(answer.status, 201, "{answer:?}");
    })
    .await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn every_response_carries_a_request_id_kept_when_sane_else_made() {
    let server = spawn(1).await;
    let addr = server.addr();
    blocking(move || {
        let mut c = Connection::open(&addr);
        let get = |extra: &str| format!("GET /healthz HTTP/1.1\r\nHost: {addr}{extra}");
        let kept = c.request(&get("\r\nX-Request-Id: trainer-7.run:3_x"), "").expect("answered");
        assert_eq!(kept.header("x-request-id"), Some("trainer-7.run:3_x"), "{kept:?}");
        let mut made = Vec::new();
        for extra in [
            "",
            "\r\nX-Request-Id: has space",
            &format!("\r\nX-Request-Id: {}", "x".repeat(129)),
            "\r\nX-Request-Id: a\r\nX-Request-Id: b",
        ] {
            let answer = c.request(&get(extra), "").expect("answered");
            let id = answer.header("x-request-id").unwrap_or_else(|| panic!("no request id for {extra:?}: {answer:?}"));
            assert_eq!(id.len(), 36, "a UUID for {extra:?}: {id}");
            made.push(id.to_owned());
        }
        made.sort();
        made.dedup();
        assert_eq!(made.len(), 4, "each request its own id: {made:?}");
        // Errors carry it too.
        let missing =
            c.request(&format!("GET /nowhere HTTP/1.1\r\nHost: {addr}\r\nX-Request-Id: abc"), "").expect("answered");
        assert_eq!((missing.status, missing.header("x-request-id")), (404, Some("abc")), "{missing:?}");
    })
    .await;
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn the_request_time_limit_is_the_configured_one() {
    let server = spawn_with(1, |config| config.request_timeout = Duration::from_secs(1)).await;
    let addr = server.addr();
    blocking(move || {
        let mut c = Connection::open(&addr);
        let head = format!(
            "POST /v1/learners HTTP/1.1\r\nHost: {addr}\r\nAuthorization: Bearer {TOKEN}\r\n\
             Content-Type: application/json\r\nContent-Length: 10\r\n\r\n{{"
        );
        assert!(c.send(head.as_bytes()));
        // The rest of the body never comes: 408 after the 1 s limit, not the default 60 s.
        let started = std::time::Instant::now();
        let answer = c.response(Duration::from_secs(10)).expect("answered within 10 s");
        assert_json_error(&answer, 408, "timeout");
        assert!(started.elapsed() >= Duration::from_millis(900), "{:?}", started.elapsed());
    })
    .await;
}
