//! The explorer's API over loopback: one `POST /api/eig` at the page's size (1,001 speeds)
//! to a running `bike serve`, answered and read whole (request, analysis, JSON, transfer).
//! Each request is for a new bicycle, as a moving slider sends them (the server keeps its
//! last answers, so a repeated request would measure only the transfer: that is the
//! `cached` case).
//!
//! Run with `cargo bench -p bike-cli --bench api`.

use criterion::{Criterion, criterion_group, criterion_main};
use std::io::{BufRead, BufReader, Read, Write};
use std::net::TcpStream;
use std::process::{Command, Stdio};

fn post(address: &str, body: &str) -> usize {
    let mut stream = TcpStream::connect(address).expect("the server listens");
    write!(
        stream,
        "POST /api/eig HTTP/1.1\r\nHost: {address}\r\nContent-Length: {}\r\nConnection: close\r\n\r\n{body}",
        body.len()
    )
    .expect("the request is sent");
    let mut reply = Vec::new();
    stream.read_to_end(&mut reply).expect("the answer is read");
    assert!(
        reply.starts_with(b"HTTP/1.1 200"),
        "{}",
        String::from_utf8_lossy(&reply[..80])
    );
    reply.len()
}

fn api(c: &mut Criterion) {
    let mut server = Command::new(env!("CARGO_BIN_EXE_bike"))
        .args(["serve", "--port", "0"])
        .stdout(Stdio::piped())
        .spawn()
        .expect("bike serve starts");
    let mut line = String::new();
    BufReader::new(server.stdout.take().expect("stdout"))
        .read_line(&mut line)
        .expect("the address line");
    let address = line
        .trim()
        .trim_start_matches("serving on http://")
        .trim_end_matches('/')
        .to_string();
    let mut group = c.benchmark_group("api");
    let mut k = 0u64;
    let mut new_trail = move || {
        k += 1;
        format!(
            "{{\"bicycle\": {{\"base\": \"road-bike\", \"set\": {{\"trail\": {}}}}}, \"speeds\": \"0:10:0.01\"}}",
            0.07 + 1e-9 * k as f64
        )
    };
    group.bench_function("eig_1001_speeds_road_bike_new_trail", |b| {
        b.iter(|| post(&address, &new_trail()))
    });
    let mut n = 0u64;
    let mut new_benchmark = move || {
        n += 1;
        format!(
            "{{\"bicycle\": \"benchmark\", \"speeds\": \"0:{}:0.01\"}}",
            10.0 + 1e-9 * n as f64
        )
    };
    group.bench_function("eig_1001_speeds_benchmark_new_grid", |b| {
        b.iter(|| post(&address, &new_benchmark()))
    });
    let body = "{\"bicycle\": \"benchmark\", \"speeds\": \"0:10:0.01\"}";
    group.bench_function("eig_1001_speeds_cached", |b| {
        b.iter(|| post(&address, body))
    });
    group.finish();
    let _ = server.kill();
    let _ = server.wait();
}

criterion_group!(benches, api);
criterion_main!(benches);
