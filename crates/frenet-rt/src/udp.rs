//! The datagram protocol between the loop and `frenet arm-sim --udp` (docs/realtime.md), its
//! client ([`UdpRobot`]) and its server ([`serve`]). Loopback only. Fixed little-endian
//! layouts, each datagram ending with the CRC-32 (IEEE, as zlib's) of the bytes before it.
//!
//! State (arm → loop), 28 + 24n bytes:
//! `magic "FRNS" | version u16 = 1 | n u16 | seq u64 | t f64 | q[n] f64 | q̇[n] f64 | τ[n] f64 | crc u32`
//! Command (loop → arm), 28 + 8n bytes:
//! `magic "FRNC" | version u16 = 1 | n u16 | seq u64 | mode u32 | 0 u32 | u[n] f64 | crc u32`
//! with mode 0 = torque u, 1 = hold (the arm's own hold from now on), 2 = bye (the client
//! leaves; the server ends), 3 = hello (the client is here: start sending states).

use std::net::{SocketAddr, UdpSocket};
use std::time::{Duration, Instant};

use crate::faults::{FaultyLink, SimFaults};
use crate::plant::PlantSim;
use crate::robot::{Robot, RobotState};

pub const STATE_MAGIC: &[u8; 4] = b"FRNS";
pub const COMMAND_MAGIC: &[u8; 4] = b"FRNC";
pub const VERSION: u16 = 1;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    Torque = 0,
    Hold = 1,
    Bye = 2,
    Hello = 3,
}

const fn crc_table() -> [u32; 256] {
    let mut t = [0u32; 256];
    let mut i = 0;
    while i < 256 {
        let mut c = i as u32;
        let mut k = 0;
        while k < 8 {
            c = if c & 1 != 0 {
                0xEDB8_8320 ^ (c >> 1)
            } else {
                c >> 1
            };
            k += 1;
        }
        t[i] = c;
        i += 1;
    }
    t
}
static CRC: [u32; 256] = crc_table();

/// CRC-32 (IEEE 802.3, reflected, as zlib's `crc32`).
pub fn crc32(bytes: &[u8]) -> u32 {
    let mut c = !0u32;
    for &b in bytes {
        c = CRC[((c ^ u32::from(b)) & 0xFF) as usize] ^ (c >> 8);
    }
    !c
}

pub fn state_len(n: usize) -> usize {
    28 + 24 * n
}

pub fn command_len(n: usize) -> usize {
    28 + 8 * n
}

fn put_f64s(buf: &mut [u8], at: usize, v: &[f64]) -> usize {
    for (i, x) in v.iter().enumerate() {
        buf[at + 8 * i..at + 8 * i + 8].copy_from_slice(&x.to_le_bytes());
    }
    at + 8 * v.len()
}

fn get_f64s(buf: &[u8], at: usize, v: &mut [f64]) -> usize {
    for (i, x) in v.iter_mut().enumerate() {
        *x = f64::from_le_bytes(buf[at + 8 * i..at + 8 * i + 8].try_into().expect("8 bytes"));
    }
    at + 8 * v.len()
}

fn seal(buf: &mut [u8]) {
    let end = buf.len() - 4;
    let c = crc32(&buf[..end]);
    buf[end..].copy_from_slice(&c.to_le_bytes());
}

/// Why a datagram was refused.
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
pub enum DecodeError {
    #[error("length {0}, expected {1}")]
    Length(usize, usize),
    #[error("bad magic")]
    Magic,
    #[error("version {0}, expected 1")]
    Version(u16),
    #[error("{0} joints, expected {1}")]
    Joints(u16, usize),
    #[error("checksum mismatch")]
    Checksum,
    #[error("unknown mode {0}")]
    Mode(u32),
}

fn check(buf: &[u8], magic: &[u8; 4], len: usize, n: usize) -> Result<(), DecodeError> {
    if buf.len() != len {
        return Err(DecodeError::Length(buf.len(), len));
    }
    if &buf[..4] != magic {
        return Err(DecodeError::Magic);
    }
    let v = u16::from_le_bytes([buf[4], buf[5]]);
    if v != VERSION {
        return Err(DecodeError::Version(v));
    }
    let m = u16::from_le_bytes([buf[6], buf[7]]);
    if usize::from(m) != n {
        return Err(DecodeError::Joints(m, n));
    }
    let end = len - 4;
    if crc32(&buf[..end]).to_le_bytes() != buf[end..] {
        return Err(DecodeError::Checksum);
    }
    Ok(())
}

fn header(buf: &mut [u8], magic: &[u8; 4], n: usize, seq: u64) {
    buf[..4].copy_from_slice(magic);
    buf[4..6].copy_from_slice(&VERSION.to_le_bytes());
    buf[6..8].copy_from_slice(&(n as u16).to_le_bytes());
    buf[8..16].copy_from_slice(&seq.to_le_bytes());
}

/// Encodes a state into `buf` (length [`state_len`]).
pub fn encode_state(st: &RobotState, buf: &mut [u8]) {
    let n = st.q.len();
    header(buf, STATE_MAGIC, n, st.seq);
    buf[16..24].copy_from_slice(&st.t.to_le_bytes());
    let at = put_f64s(buf, 24, &st.q);
    let at = put_f64s(buf, at, &st.q_dot);
    put_f64s(buf, at, &st.tau);
    seal(buf);
}

pub fn decode_state(buf: &[u8], st: &mut RobotState) -> Result<(), DecodeError> {
    let n = st.q.len();
    check(buf, STATE_MAGIC, state_len(n), n)?;
    st.seq = u64::from_le_bytes(buf[8..16].try_into().expect("8 bytes"));
    st.t = f64::from_le_bytes(buf[16..24].try_into().expect("8 bytes"));
    let at = get_f64s(buf, 24, &mut st.q);
    let at = get_f64s(buf, at, &mut st.q_dot);
    get_f64s(buf, at, &mut st.tau);
    Ok(())
}

pub fn encode_command(seq: u64, mode: Mode, u: &[f64], buf: &mut [u8]) {
    header(buf, COMMAND_MAGIC, u.len(), seq);
    buf[16..20].copy_from_slice(&(mode as u32).to_le_bytes());
    buf[20..24].fill(0);
    put_f64s(buf, 24, u);
    seal(buf);
}

pub fn decode_command(buf: &[u8], u: &mut [f64]) -> Result<(u64, Mode), DecodeError> {
    let n = u.len();
    check(buf, COMMAND_MAGIC, command_len(n), n)?;
    let seq = u64::from_le_bytes(buf[8..16].try_into().expect("8 bytes"));
    let mode = match u32::from_le_bytes(buf[16..20].try_into().expect("4 bytes")) {
        0 => Mode::Torque,
        1 => Mode::Hold,
        2 => Mode::Bye,
        3 => Mode::Hello,
        m => return Err(DecodeError::Mode(m)),
    };
    get_f64s(buf, 24, u);
    Ok((seq, mode))
}

/// Refuses anything but a loopback address.
pub fn loopback(addr: &str) -> Result<SocketAddr, String> {
    let a: SocketAddr = addr
        .parse()
        .map_err(|_| format!("'{addr}': expected an address such as 127.0.0.1:PORT"))?;
    if !a.ip().is_loopback() {
        return Err(format!(
            "'{addr}': only loopback addresses (127.0.0.1, ::1) are allowed"
        ));
    }
    Ok(a)
}

/// The loop's end: a non-blocking socket connected to the arm.
#[derive(Debug)]
pub struct UdpRobot {
    sock: UdpSocket,
    n: usize,
    rx: Vec<u8>,
    tx: Vec<u8>,
    scratch: RobotState,
    got: bool,
    /// The newest seq received, and the packets received newer than every one before.
    newest: u64,
    received: u64,
    /// Datagrams refused (length, magic, version, joints, checksum).
    pub refused: u64,
}

impl UdpRobot {
    /// Connects to the arm at `addr` (loopback) and says hello.
    pub fn connect(addr: SocketAddr, n: usize) -> std::io::Result<UdpRobot> {
        let local: SocketAddr = if addr.is_ipv4() {
            "127.0.0.1:0"
        } else {
            "[::1]:0"
        }
        .parse()
        .expect("a valid address");
        let sock = UdpSocket::bind(local)?;
        sock.connect(addr)?;
        sock.set_nonblocking(true)?;
        let mut r = UdpRobot {
            sock,
            n,
            rx: vec![0; state_len(n) + 64],
            tx: vec![0; command_len(n)],
            scratch: RobotState::new(n),
            got: false,
            newest: 0,
            received: 0,
            refused: 0,
        };
        r.command(0, Mode::Hello, &vec![0.0; n]);
        Ok(r)
    }

    fn command(&mut self, seq: u64, mode: Mode, u: &[f64]) {
        encode_command(seq, mode, u, &mut self.tx);
        // A lost command is the arm's problem to detect (its own watchdog), as on a real arm.
        let _ = self.sock.send(&self.tx);
    }
}

impl Robot for UdpRobot {
    fn n(&self) -> usize {
        self.n
    }

    fn read(&mut self, state: &mut RobotState) -> bool {
        // Drain the socket: keep the newest valid packet.
        while let Ok(len) = self.sock.recv(&mut self.rx) {
            match decode_state(&self.rx[..len], &mut self.scratch) {
                Ok(()) => {
                    if !self.got || self.scratch.seq > state.seq {
                        state.copy_from(&self.scratch);
                    }
                    if !self.got || self.scratch.seq > self.newest {
                        self.newest = self.scratch.seq;
                        self.received += 1;
                    }
                    self.got = true;
                }
                Err(_) => self.refused += 1,
            }
        }
        self.got
    }

    fn received(&self) -> u64 {
        self.received
    }

    fn send(&mut self, seq: u64, u: &[f64]) {
        self.command(seq, Mode::Torque, u);
    }

    fn hold(&mut self) {
        let z = [0.0; 64];
        let n = self.n;
        self.command(0, Mode::Hold, &z[..n.min(64)]);
    }
}

impl Drop for UdpRobot {
    fn drop(&mut self) {
        let z = vec![0.0; self.n];
        self.command(0, Mode::Bye, &z);
    }
}

/// What [`serve`] did.
#[derive(Clone, Debug, Default)]
pub struct ServeReport {
    pub states_sent: u64,
    pub commands: u64,
    pub refused: u64,
    pub held: bool,
}

/// Serves `plant` on `sock` every `period` seconds: waits for a client's hello, then sends a
/// state each period, holds its newest torque command (the plant in its own hold until the
/// first), and ends on bye or after `idle` seconds without a datagram from the client. The
/// states go through `faults` ([`FaultyLink`], as the `sim` backend's), on a clock that starts
/// at the client's first hello.
pub fn serve(
    sock: &UdpSocket,
    mut plant: PlantSim,
    period: f64,
    idle: Duration,
    faults: SimFaults,
) -> std::io::Result<ServeReport> {
    let n = plant.n();
    sock.set_nonblocking(true)?;
    let mut rep = ServeReport::default();
    let mut rx = vec![0u8; command_len(n) + 64];
    let mut tx = vec![0u8; state_len(n)];
    let mut u = vec![0.0; n];
    let mut cmd = vec![0.0; n];
    let mut peer: Option<SocketAddr> = None;
    let mut link = FaultyLink::new(n, period, faults);
    let mut hello: Option<Instant> = None;
    let mut commanded = false;
    let mut last_heard = Instant::now();
    let start = Instant::now();
    let mut k: u64 = 0;
    loop {
        let deadline = start + Duration::from_secs_f64((k + 1) as f64 * period);
        if let Some(w) = deadline.checked_duration_since(Instant::now()) {
            std::thread::sleep(w);
        }
        // Woken m periods late: the plant advances the m periods, one state is sent (no burst).
        let now_k = ((start.elapsed().as_secs_f64() / period).floor() as u64).max(k + 1);
        let steps = now_k - k;
        k = now_k;
        loop {
            match sock.recv_from(&mut rx) {
                Ok((len, from)) => match decode_command(&rx[..len], &mut cmd) {
                    Ok((_, mode)) => {
                        last_heard = Instant::now();
                        peer = Some(from);
                        rep.commands += 1;
                        match mode {
                            Mode::Hello => {
                                hello.get_or_insert_with(Instant::now);
                            }
                            Mode::Torque => {
                                u.copy_from_slice(&cmd);
                                commanded = true;
                            }
                            Mode::Hold => {
                                plant.hold();
                                rep.held = true;
                            }
                            Mode::Bye => return Ok(rep),
                        }
                    }
                    Err(_) => rep.refused += 1,
                },
                Err(e) if e.kind() == std::io::ErrorKind::WouldBlock => break,
                Err(e) if e.kind() == std::io::ErrorKind::ConnectionRefused => break,
                Err(e) => return Err(e),
            }
        }
        if peer.is_some() && last_heard.elapsed() > idle {
            return Ok(rep);
        }
        for _ in 0..steps {
            if commanded {
                plant.step(&u, period);
            } else {
                plant.idle(period);
            }
        }
        if let (Some(p), Some(h)) = (peer, hello) {
            let now = h.elapsed().as_secs_f64();
            link.send(now, |st| plant.packet(st));
            link.deliver(now, |st| {
                encode_state(st, &mut tx);
                // The client may be gone for a moment: the idle timeout ends the serving.
                if sock.send_to(&tx, p).is_ok() {
                    rep.states_sent += 1;
                }
            });
        }
    }
}
