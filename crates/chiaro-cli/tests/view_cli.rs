//! `chiaro view` as a command: it prints a URL with the token, serves the
//! page there (403 without the token), stops cleanly on Ctrl-C (SIGINT) with
//! status 0, warns for another --host and refuses a missing --save-dir.

use std::io::{BufRead, BufReader, Read, Write};
use std::net::TcpStream;
use std::process::{Command, Stdio};

fn status_line(host: &str, path: &str) -> String {
    let mut s = TcpStream::connect(host).unwrap();
    write!(s, "GET {path} HTTP/1.1\r\nHost: {host}\r\n\r\n").unwrap();
    let mut text = String::new();
    s.read_to_string(&mut text).unwrap();
    text.lines().next().unwrap_or("").to_string()
}

#[test]
fn view_serves_its_url_and_stops_on_ctrl_c() {
    let mut child = Command::new(env!("CARGO_BIN_EXE_chiaro"))
        .args(["view", "--port", "0"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut line = String::new();
    BufReader::new(child.stdout.take().unwrap()).read_line(&mut line).unwrap();
    let url = line.split_whitespace().find(|w| w.starts_with("http://")).expect("a URL").to_string();
    let (host, token) = url.trim_start_matches("http://").split_once('/').unwrap();
    assert!(host.starts_with("127.0.0.1:"), "binds 127.0.0.1 by default: {url}");
    assert_eq!(token.trim_end_matches('/').len(), 32, "a 128-bit token in hex: {url}");
    assert!(status_line(host, &format!("/{token}")).contains("200"));
    assert!(status_line(host, "/").contains("403"));
    let killed = Command::new("kill").args(["-INT", &child.id().to_string()]).status().unwrap();
    assert!(killed.success());
    let status = child.wait().unwrap();
    assert_eq!(status.code(), Some(0), "a clean stop on Ctrl-C");
}

#[test]
fn view_refuses_a_missing_save_dir_and_warns_for_another_host() {
    let out = Command::new(env!("CARGO_BIN_EXE_chiaro")).args(["view", "--save-dir", "no/such/folder"]).output().unwrap();
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--save-dir"), "{}", String::from_utf8_lossy(&out.stderr));
    let out = Command::new(env!("CARGO_BIN_EXE_chiaro")).args(["view", "--host", "256.0.0.1"]).output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("warning: listening on 256.0.0.1") && err.contains("cannot listen"), "{err}");
    assert_eq!(out.status.code(), Some(1));
}
