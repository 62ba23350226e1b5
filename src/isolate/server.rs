//! `helmsman serve-fmu`: the child side. Loads one FMU, instantiates it and
//! answers the master's requests on stdin/stdout until stdin closes. Whatever
//! the FMU does to this process (a signal, an abort, a hang) the master sees
//! as a dead or silent pipe, never in its own address space.

use std::io::{self, BufReader, BufWriter, Write};
use std::path::Path;

use fmi2::import::{CallError, Fmi2Ok, Fmu, Instance};

use super::protocol::{self, KIND_ERROR, KIND_OK, KIND_STARTUP, KIND_WARNING, MAGIC, Op, Reader};

/// Serves the FMU at `path` (an archive or an unpacked folder) as instance
/// `name` until the master closes stdin. Returns an error only for a broken
/// pipe or a malformed request (the master is gone or not ours).
pub fn serve(path: &Path, name: &str) -> io::Result<()> {
    let mut input = BufReader::with_capacity(1 << 16, io::stdin().lock());
    let mut output = BufWriter::with_capacity(1 << 16, io::stdout().lock());
    let mut out = Vec::with_capacity(1 << 12);
    let started = Fmu::open(path).map_err(|e| e.to_string()).and_then(|fmu| {
        let inst = fmu.instantiate(name, false).map_err(|e| e.to_string())?;
        Ok((fmu, inst))
    });
    let (_fmu, mut inst) = match started {
        Ok(x) => x,
        Err(message) => {
            protocol::frame(&mut out, &[MAGIC, KIND_STARTUP], |o| protocol::put_str(o, &message));
            return protocol::send(&mut output, &out);
        }
    };
    protocol::frame(&mut out, &[MAGIC, KIND_OK], |_| {});
    protocol::send(&mut output, &out)?;

    let mut head = [0u8; 1];
    let mut payload = Vec::with_capacity(1 << 12);
    let mut scratch = Scratch::default();
    loop {
        // Every answer goes out before the next call: if that call kills
        // this process, the master knows which one it was.
        output.flush()?;
        if !protocol::read_frame(&mut input, &mut head, &mut payload)? {
            return Ok(());
        }
        let op = Op::from_byte(head[0])
            .ok_or_else(|| io::Error::new(io::ErrorKind::InvalidData, format!("unknown request {}", head[0])))?;
        out.clear();
        let result = call(&mut inst, op, &payload, &mut scratch)?;
        match result {
            Ok(status) => {
                let kind = if status == Fmi2Ok::Warning { KIND_WARNING } else { KIND_OK };
                protocol::frame(&mut out, &[MAGIC, kind], |o| {
                    for v in &scratch.out {
                        o.extend_from_slice(&v.to_bits().to_le_bytes());
                    }
                });
            }
            Err(e) => protocol::frame(&mut out, &[MAGIC, KIND_ERROR], |o| {
                o.extend_from_slice(&(e.status as i32).to_le_bytes());
                o.push(u8::from(e.refused));
                o.extend_from_slice(&(e.messages.len() as u32).to_le_bytes());
                for m in &e.messages {
                    protocol::put_str(o, m);
                }
            }),
        }
        output.write_all(&out)?;
    }
}

/// Buffers reused across calls, so serving a step allocates nothing.
#[derive(Default)]
struct Scratch {
    vr: Vec<u32>,
    reals: Vec<f64>,
    ints: Vec<i32>,
    bools: Vec<bool>,
    /// What `fmi2GetReal` read.
    out: Vec<f64>,
}

/// Reads `n` then `n` value references into `vr`.
fn read_vrs(r: &mut Reader, vr: &mut Vec<u32>) -> io::Result<()> {
    let n = r.count(4)?;
    vr.clear();
    for _ in 0..n {
        vr.push(r.u32()?);
    }
    Ok(())
}

/// Decodes one request and makes the call; `s.out` receives what
/// `fmi2GetReal` read (and is emptied for every other call).
fn call(inst: &mut Instance, op: Op, payload: &[u8], s: &mut Scratch) -> io::Result<Result<Fmi2Ok, CallError>> {
    s.out.clear();
    let mut r = Reader::new(payload);
    Ok(match op {
        Op::SetupExperiment => {
            let (tf, tol, start, sf, stop) = (r.u8()?, r.f64()?, r.f64()?, r.u8()?, r.f64()?);
            inst.setup_experiment((tf != 0).then_some(tol), start, (sf != 0).then_some(stop))
        }
        Op::EnterInitializationMode => inst.enter_initialization_mode(),
        Op::ExitInitializationMode => inst.exit_initialization_mode(),
        Op::Terminate => inst.terminate(),
        Op::Reset => inst.reset(),
        Op::DoStep => {
            let (t, h, flag) = (r.f64()?, r.f64()?, r.u8()?);
            inst.do_step(t, h, flag != 0)
        }
        Op::GetReal => {
            read_vrs(&mut r, &mut s.vr)?;
            s.out.resize(s.vr.len(), 0.0);
            let res = inst.get_real(&s.vr, &mut s.out);
            if res.is_err() {
                s.out.clear();
            }
            res
        }
        Op::SetReal => {
            read_vrs(&mut r, &mut s.vr)?;
            s.reals.clear();
            for _ in 0..s.vr.len() {
                s.reals.push(r.f64()?);
            }
            inst.set_real(&s.vr, &s.reals)
        }
        Op::SetInteger => {
            read_vrs(&mut r, &mut s.vr)?;
            s.ints.clear();
            for _ in 0..s.vr.len() {
                s.ints.push(r.i32()?);
            }
            inst.set_integer(&s.vr, &s.ints)
        }
        Op::SetBoolean => {
            read_vrs(&mut r, &mut s.vr)?;
            s.bools.clear();
            for _ in 0..s.vr.len() {
                s.bools.push(r.u8()? != 0);
            }
            inst.set_boolean(&s.vr, &s.bools)
        }
    })
}
