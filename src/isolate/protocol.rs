//! The wire format between the master and a `helmsman serve-fmu` child.
//!
//! Little-endian, length-prefixed frames over the child's stdin (requests)
//! and stdout (responses), one response per request, in order:
//!
//! ```text
//! request:  op u8 | len u32 | payload
//! response: MAGIC u8 | kind u8 | len u32 | payload
//! ```
//!
//! Reals travel as their IEEE 754 bits, so an isolated run is bit-identical
//! to an in-process one. A response of kind [`KIND_ERROR`] carries the
//! `CallError` (status i32, refused u8, message count u32, each message as
//! len u32 + UTF-8); the others carry the call's outputs (`fmi2GetReal`:
//! the values, in order). The child greets with one response before the first
//! request: [`KIND_OK`] once its instance exists, [`KIND_STARTUP`] with a
//! message when it cannot load or instantiate the FMU.

use std::io::{self, Read, Write};

/// First byte of every response: output that is not ours (an FMU printing
/// to stdout) is caught as a protocol error, not misread as values.
pub const MAGIC: u8 = 0xA5;

/// `fmi2OK`.
pub const KIND_OK: u8 = 0;
/// `fmi2Warning`.
pub const KIND_WARNING: u8 = 1;
/// The call failed: a serialized `CallError` follows.
pub const KIND_ERROR: u8 = 2;
/// The child could not load or instantiate the FMU: a message follows.
pub const KIND_STARTUP: u8 = 3;

/// The requests, one per FMI function the master calls.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u8)]
pub enum Op {
    /// tolerance flag u8, tolerance f64, start f64, stop flag u8, stop f64.
    SetupExperiment = 1,
    /// No payload.
    EnterInitializationMode = 2,
    /// No payload.
    ExitInitializationMode = 3,
    /// No payload.
    Terminate = 4,
    /// No payload.
    Reset = 5,
    /// t f64, h f64, noSetFMUStatePriorToCurrentPoint u8.
    DoStep = 6,
    /// n u32, n × vr u32; response: n × f64.
    GetReal = 7,
    /// n u32, n × vr u32, n × f64.
    SetReal = 8,
    /// n u32, n × vr u32, n × i32.
    SetInteger = 9,
    /// n u32, n × vr u32, n × u8.
    SetBoolean = 10,
}

impl Op {
    /// The FMI function this request calls, for messages.
    pub fn function(self) -> &'static str {
        match self {
            Op::SetupExperiment => "fmi2SetupExperiment",
            Op::EnterInitializationMode => "fmi2EnterInitializationMode",
            Op::ExitInitializationMode => "fmi2ExitInitializationMode",
            Op::Terminate => "fmi2Terminate",
            Op::Reset => "fmi2Reset",
            Op::DoStep => "fmi2DoStep",
            Op::GetReal => "fmi2GetReal",
            Op::SetReal => "fmi2SetReal",
            Op::SetInteger => "fmi2SetInteger",
            Op::SetBoolean => "fmi2SetBoolean",
        }
    }

    /// The request of a byte, if any.
    pub fn from_byte(b: u8) -> Option<Op> {
        Some(match b {
            1 => Op::SetupExperiment,
            2 => Op::EnterInitializationMode,
            3 => Op::ExitInitializationMode,
            4 => Op::Terminate,
            5 => Op::Reset,
            6 => Op::DoStep,
            7 => Op::GetReal,
            8 => Op::SetReal,
            9 => Op::SetInteger,
            10 => Op::SetBoolean,
            _ => return None,
        })
    }
}

/// Largest payload either side accepts (a bound against garbage lengths).
pub const MAX_PAYLOAD: usize = 64 << 20;

/// Appends one frame (`head`, then the payload length, then the payload
/// written by `body`) to `out`.
pub fn frame(out: &mut Vec<u8>, head: &[u8], body: impl FnOnce(&mut Vec<u8>)) {
    out.extend_from_slice(head);
    let at = out.len();
    out.extend_from_slice(&[0; 4]);
    body(out);
    let len = (out.len() - at - 4) as u32;
    out[at..at + 4].copy_from_slice(&len.to_le_bytes());
}

/// Reads one length-prefixed payload into `buf` (reused), after a header of
/// `head.len()` bytes. `Ok(false)` at a clean end of input before the header.
pub fn read_frame(r: &mut impl Read, head: &mut [u8], buf: &mut Vec<u8>) -> io::Result<bool> {
    let mut first = [0u8; 1];
    loop {
        match r.read(&mut first) {
            Ok(0) => return Ok(false),
            Ok(_) => break,
            Err(e) if e.kind() == io::ErrorKind::Interrupted => continue,
            Err(e) => return Err(e),
        }
    }
    head[0] = first[0];
    r.read_exact(&mut head[1..])?;
    let mut len = [0u8; 4];
    r.read_exact(&mut len)?;
    let len = u32::from_le_bytes(len) as usize;
    if len > MAX_PAYLOAD {
        return Err(io::Error::new(io::ErrorKind::InvalidData, format!("frame of {len} bytes")));
    }
    buf.clear();
    buf.resize(len, 0);
    r.read_exact(buf)?;
    Ok(true)
}

/// Appends `n` then the value references.
pub fn put_vrs(out: &mut Vec<u8>, vrs: &[u32]) {
    out.extend_from_slice(&(vrs.len() as u32).to_le_bytes());
    for v in vrs {
        out.extend_from_slice(&v.to_le_bytes());
    }
}

/// Appends a string as len u32 + UTF-8.
pub fn put_str(out: &mut Vec<u8>, s: &str) {
    out.extend_from_slice(&(s.len() as u32).to_le_bytes());
    out.extend_from_slice(s.as_bytes());
}

/// A cursor over a payload; every read checks the length.
pub struct Reader<'a> {
    data: &'a [u8],
}

impl<'a> Reader<'a> {
    /// A reader over `data`.
    pub fn new(data: &'a [u8]) -> Self {
        Reader { data }
    }

    fn take(&mut self, n: usize) -> io::Result<&'a [u8]> {
        if self.data.len() < n {
            return Err(io::Error::new(io::ErrorKind::InvalidData, "truncated frame"));
        }
        let (a, b) = self.data.split_at(n);
        self.data = b;
        Ok(a)
    }

    /// One byte.
    pub fn u8(&mut self) -> io::Result<u8> {
        Ok(self.take(1)?[0])
    }

    /// One u32.
    pub fn u32(&mut self) -> io::Result<u32> {
        let b = self.take(4)?;
        Ok(u32::from_le_bytes([b[0], b[1], b[2], b[3]]))
    }

    /// One i32.
    pub fn i32(&mut self) -> io::Result<i32> {
        Ok(self.u32()? as i32)
    }

    /// One f64, from its bits.
    pub fn f64(&mut self) -> io::Result<f64> {
        let b = self.take(8)?;
        let mut a = [0u8; 8];
        a.copy_from_slice(b);
        Ok(f64::from_bits(u64::from_le_bytes(a)))
    }

    /// A string written by [`put_str`].
    pub fn string(&mut self) -> io::Result<String> {
        let n = self.u32()? as usize;
        Ok(String::from_utf8_lossy(self.take(n)?).into_owned())
    }

    /// A count of `item_bytes`-sized items that must fit in what is left.
    pub fn count(&mut self, item_bytes: usize) -> io::Result<usize> {
        let n = self.u32()? as usize;
        if n.saturating_mul(item_bytes) > self.data.len() {
            return Err(io::Error::new(io::ErrorKind::InvalidData, "count beyond the frame"));
        }
        Ok(n)
    }
}

/// Writes `bytes` and flushes.
pub fn send(w: &mut impl Write, bytes: &[u8]) -> io::Result<()> {
    w.write_all(bytes)?;
    w.flush()
}
