//! `bike serve` under random bodies: whatever JSON (or not) a client sends to any endpoint,
//! the answer is a success or a refusal with one line (200, 400, 413, 422 or 503), never a
//! server fault (500) or a request that does not end.

use super::serve::Server;
use proptest::prelude::*;
use serde_json::{Map, Value, json};
use std::io::{Read, Write};
use std::net::TcpStream;

const ENDPOINTS: [&str; 6] = [
    "/api/eig",
    "/api/sim",
    "/api/turns",
    "/api/sweep",
    "/api/design",
    "/api/response",
];

/// The option names the endpoints know (so that the random bodies reach the analyses, not
/// only the unknown-option refusal), and a few they do not.
const KEYS: [&str; 24] = [
    "bicycle",
    "speeds",
    "handlebar",
    "speed",
    "lean",
    "steer",
    "lean_rate",
    "steer_rate",
    "duration",
    "rate",
    "steer_torque",
    "lean_torque",
    "controller",
    "rtol",
    "atol",
    "linear",
    "trajectory",
    "format",
    "max_step",
    "min_points",
    "vary",
    "frequencies",
    "base",
    "set",
];

/// Numbers as they come: ordinary, extreme, negative, zero, and numbers written as strings.
fn number() -> impl Strategy<Value = Value> {
    prop_oneof![
        (-20.0f64..20.0).prop_map(|x| json!(x)),
        prop::sample::select(vec![
            0.0,
            -0.0,
            1e-300,
            1e300,
            -1e300,
            f64::MAX,
            f64::MIN_POSITIVE
        ])
        .prop_map(|x| json!(x)),
        (0u64..200_000).prop_map(|n| json!(n)),
        prop::sample::select(vec!["NaN", "inf", "-inf", "1e999", "5deg", "-90deg", "x"])
            .prop_map(|s| json!(s)),
    ]
}

/// Strings shaped like the options' own syntax (grids, torque signals, controllers,
/// presets), broken in the ways people break them.
fn text() -> impl Strategy<Value = Value> {
    prop_oneof![
        prop::sample::select(vec![
            "benchmark",
            "road-bike",
            "0:10:0.01",
            "0:10:0",
            "10:0:-1",
            "0:1e9:1e-9",
            "0.1:100:200",
            "c=0.04:0.1:0.02",
            "head_angle=70deg:74deg:2deg",
            "trail=0:0:0",
            "w=-1:1:0.5",
            "step:1:2",
            "sine:1:2",
            "pulse:0:0:1",
            "csv:/etc/passwd",
            "lqr",
            "gains:1,2",
            "scheduled",
            "mcap",
            "json",
            "reversed",
            "",
            "::",
            "1:2",
            "nan:nan:nan",
        ])
        .prop_map(|s| json!(s)),
        "[ -~]{0,24}".prop_map(|s| json!(s)),
    ]
}

fn leaf() -> impl Strategy<Value = Value> {
    prop_oneof![
        4 => number(),
        4 => text(),
        1 => any::<bool>().prop_map(Value::Bool),
        1 => Just(Value::Null),
    ]
}

/// A value: a leaf, or a small array or object of values.
fn value() -> impl Strategy<Value = Value> {
    leaf().prop_recursive(3, 16, 4, |inner| {
        prop_oneof![
            prop::collection::vec(inner.clone(), 0..4).prop_map(Value::Array),
            prop::collection::vec((prop::sample::select(KEYS.to_vec()), inner), 0..4).prop_map(
                |kv| Value::Object(kv.into_iter().map(|(k, v)| (k.to_string(), v)).collect())
            ),
        ]
    })
}

/// A request body: an object of known (and a few unknown) options, or any other JSON, or
/// bytes that are no JSON at all.
fn body() -> impl Strategy<Value = Vec<u8>> {
    let object = prop::collection::vec(
        (
            prop_oneof![9 => prop::sample::select(KEYS.to_vec()).prop_map(str::to_string),
                        1 => "[a-z_]{1,8}"],
            value(),
        ),
        0..6,
    )
    .prop_map(|kv| {
        Value::Object(kv.into_iter().collect::<Map<_, _>>())
            .to_string()
            .into_bytes()
    });
    prop_oneof![
        8 => object,
        1 => value().prop_map(|v| v.to_string().into_bytes()),
        1 => prop::collection::vec(any::<u8>(), 0..64),
    ]
}

/// The status of `body` posted to `path`, or a panic naming the request if the reply does
/// not come within `timeout` (a request that does not end).
fn status(server: &Server, path: &str, body: &[u8]) -> u16 {
    let mut stream = TcpStream::connect(&server.address).unwrap();
    stream
        .set_read_timeout(Some(std::time::Duration::from_secs(60)))
        .unwrap();
    let head = format!(
        "POST {path} HTTP/1.1\r\nHost: x\r\nContent-Type: application/json\r\nContent-Length: {}\r\nConnection: close\r\n\r\n",
        body.len()
    );
    stream.write_all(head.as_bytes()).unwrap();
    let _ = stream.write_all(body);
    let mut reply = Vec::new();
    if let Err(e) = stream.read_to_end(&mut reply) {
        panic!("{path} {}: no answer: {e}", String::from_utf8_lossy(body));
    }
    let text = String::from_utf8_lossy(&reply);
    text.split_whitespace()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or_else(|| {
            panic!(
                "{path} {}: no status in {text:?}",
                String::from_utf8_lossy(body)
            )
        })
}

/// Every endpoint, 256 random bodies: no 500, no hang, and each answer has its status. One
/// server for all the cases (started here, stopped when the test ends).
#[test]
fn no_body_gives_a_server_fault_or_a_hang() {
    let server = Server::start(&[]);
    let config = ProptestConfig {
        cases: 256,
        failure_persistence: None,
        ..ProptestConfig::default()
    };
    let mut runner = proptest::test_runner::TestRunner::new(config);
    let seen = std::cell::RefCell::new(std::collections::BTreeMap::<u16, usize>::new());
    let result = runner.run(&(body(), 0..ENDPOINTS.len()), |(body, endpoint)| {
        let path = ENDPOINTS[endpoint];
        let code = status(&server, path, &body);
        *seen.borrow_mut().entry(code).or_default() += 1;
        prop_assert!(
            [200, 400, 413, 422, 503].contains(&code),
            "{} {}: status {}",
            path,
            String::from_utf8_lossy(&body),
            code
        );
        Ok(())
    });
    if let Err(e) = result {
        panic!("{e}");
    }
    let seen = seen.into_inner();
    eprintln!("random bodies answered, by status: {seen:?}");
    // Some bodies get through to the analyses: the test is not only of the parsers.
    assert!(seen.get(&200).copied().unwrap_or(0) > 0, "{seen:?}");
}
