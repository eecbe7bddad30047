//! `imitate healthcheck`, the container's health check, as Docker runs it: the real binary
//! against a real server on a random loopback port, against a closed port, and against
//! listeners that answer wrongly or not at all. Its exit status is the whole contract.

use std::io::{Read, Write};
use std::net::TcpListener;
use std::process::{Command, Output};
use std::time::{Duration, Instant};

use crate::common::service::spawn;

/// Runs `imitate healthcheck ARGS` (with `IMITATE_BIND` set to `bind`, or removed) off the
/// async runtime, so that an in-process server keeps answering meanwhile.
async fn healthcheck(args: &[&str], bind: Option<&str>) -> Output {
    let args: Vec<String> = args.iter().map(|a| (*a).to_owned()).collect();
    let bind = bind.map(str::to_owned);
    tokio::task::spawn_blocking(move || {
        let mut command = Command::new(env!("CARGO_BIN_EXE_imitate"));
        command.arg("healthcheck").args(&args);
        match bind {
            Some(bind) => command.env("IMITATE_BIND", bind),
            None => command.env_remove("IMITATE_BIND"),
        };
        command.output().expect("the binary runs")
    })
    .await
    .expect("the healthcheck thread")
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

/// Exit status 1, `expected` on stderr, no panic.
fn assert_unhealthy(out: &Output, expected: &str) {
    let stderr = text(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "stderr: {stderr}");
    assert!(stderr.contains(expected), "expected {expected:?} in {stderr:?}");
    assert!(!stderr.contains("panicked"), "{stderr}");
}

/// A listener on 127.0.0.1:0 that answers each connection with `answer` (after reading the
/// request head), or holds it open without a word when `answer` is None.
fn fake_server(answer: Option<&'static str>) -> String {
    let listener = TcpListener::bind("127.0.0.1:0").expect("a loopback port");
    let addr = listener.local_addr().expect("bound").to_string();
    std::thread::spawn(move || {
        let mut held = Vec::new();
        for mut stream in listener.incoming().map_while(Result::ok) {
            let mut head = [0u8; 1024];
            let _ = stream.read(&mut head);
            match answer {
                Some(answer) => {
                    let _ = stream.write_all(answer.as_bytes());
                }
                None => held.push(stream),
            }
        }
    });
    addr
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn a_running_server_is_healthy() {
    let server = spawn(0).await;
    let out = healthcheck(&["--addr", &server.addr()], None).await;
    let stdout = text(&out.stdout);
    assert_eq!(out.status.code(), Some(0), "stderr: {}", text(&out.stderr));
    assert!(stdout.starts_with(&format!("healthy: http://{}/healthz", server.addr())), "{stdout}");
    assert!(stdout.contains(r#""status":"ok""#), "{stdout}");
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn the_address_comes_from_imitate_bind_and_an_unspecified_one_is_asked_on_loopback() {
    let server = spawn(0).await;
    let port = server.addr().rsplit_once(':').map(|(_, port)| port.to_owned()).expect("a port");
    // What the image does: `serve` and `healthcheck` both read IMITATE_BIND=0.0.0.0:8080.
    let out = healthcheck(&[], Some(&format!("0.0.0.0:{port}"))).await;
    assert_eq!(out.status.code(), Some(0), "stderr: {}", text(&out.stderr));
    assert!(text(&out.stdout).contains(&format!("http://127.0.0.1:{port}/healthz")));
}

#[tokio::test]
async fn a_closed_port_is_unhealthy() {
    let addr = {
        let listener = TcpListener::bind("127.0.0.1:0").expect("a loopback port");
        listener.local_addr().expect("bound").to_string()
    }; // dropped: nothing listens there now
    let out = healthcheck(&["--addr", &addr], None).await;
    assert_unhealthy(&out, &format!("cannot connect to {addr}"));
}

#[tokio::test]
async fn any_answer_but_200_ok_is_unhealthy() {
    let unavailable =
        fake_server(Some("HTTP/1.1 503 Service Unavailable\r\nContent-Length: 2\r\nConnection: close\r\n\r\n{}"));
    assert_unhealthy(&healthcheck(&["--addr", &unavailable], None).await, "answered 503");
    let not_ok = fake_server(Some(
        "HTTP/1.1 200 OK\r\nContent-Length: 21\r\nConnection: close\r\n\r\n{\"status\":\"starting\"}",
    ));
    assert_unhealthy(&healthcheck(&["--addr", &not_ok], None).await, "without \"status\": \"ok\"");
    let not_http = fake_server(Some("SSH-2.0-OpenSSH_9.2\r\n"));
    assert_unhealthy(&healthcheck(&["--addr", &not_http], None).await, "not an HTTP answer");
}

#[tokio::test]
async fn a_server_that_never_answers_is_unhealthy_within_the_timeout() {
    let silent = fake_server(None);
    let started = Instant::now();
    let out = healthcheck(&["--addr", &silent, "--timeout", "0.5"], None).await;
    assert_unhealthy(&out, "did not answer /healthz within 0.5 s");
    assert!(started.elapsed() < Duration::from_secs(10), "took {:?}", started.elapsed());
}

#[tokio::test]
async fn a_bad_timeout_is_refused() {
    let out = healthcheck(&["--addr", "127.0.0.1:9", "--timeout", "0"], None).await;
    assert_unhealthy(&out, "--timeout must be");
}
