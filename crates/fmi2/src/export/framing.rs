//! The byte format of a serialized FMU state, independent of any model:
//!
//! | bytes | content |
//! |---|---|
//! | 8 | magic `HLMSFMU2` |
//! | 2 | format version (little endian), [`FORMAT_VERSION`] |
//! | 2 | GUID length *g* |
//! | *g* | the FMU's GUID (UTF-8) |
//! | 4 | payload length *p* |
//! | *p* | payload: the instance's snapshot, postcard-encoded |
//! | 4 | CRC-32 (IEEE) of everything before it |
//!
//! [`unframe`] checks everything but the payload; `state.rs` decodes and
//! validates that. The checksum catches corruption, not forgery: a blob with a
//! correct checksum and altered content still goes through every check of the
//! decoded values.

/// First bytes of every serialized state of this FMU family.
pub const MAGIC: &[u8; 8] = b"HLMSFMU2";
/// Version of the format; a different one is refused.
pub const FORMAT_VERSION: u16 = 1;

/// Frames `payload` as a serialized state of the FMU with this GUID, with a
/// correct header and checksum.
pub fn frame(guid: &str, payload: &[u8]) -> Vec<u8> {
    let mut out = Vec::with_capacity(payload.len() + guid.len() + 20);
    out.extend_from_slice(MAGIC);
    out.extend_from_slice(&FORMAT_VERSION.to_le_bytes());
    out.extend_from_slice(&(guid.len() as u16).to_le_bytes());
    out.extend_from_slice(guid.as_bytes());
    out.extend_from_slice(&(payload.len() as u32).to_le_bytes());
    out.extend_from_slice(payload);
    let crc = crc32fast::hash(&out);
    out.extend_from_slice(&crc.to_le_bytes());
    out
}

/// A checked frame: the GUID it names and its payload.
#[derive(Debug, PartialEq, Eq)]
pub struct Framed<'a> {
    /// The GUID of the FMU that wrote the state (lossily decoded).
    pub guid: String,
    /// The encoded snapshot.
    pub payload: &'a [u8],
}

/// Checks magic, version, lengths and checksum of a serialized state; the
/// error names the first problem found.
pub fn unframe(bytes: &[u8]) -> Result<Framed<'_>, String> {
    let take = |at: usize, n: usize| -> Result<&[u8], String> {
        at.checked_add(n)
            .and_then(|end| bytes.get(at..end))
            .ok_or_else(|| format!("the serialized state is truncated ({} bytes)", bytes.len()))
    };
    let u16_at = |at| take(at, 2).map(|b| u16::from_le_bytes([b[0], b[1]]));
    let u32_at = |at| take(at, 4).map(|b| u32::from_le_bytes([b[0], b[1], b[2], b[3]]));
    if take(0, 8)? != MAGIC {
        return Err("the data is not a serialized state of this FMU family (bad magic)".into());
    }
    let version = u16_at(8)?;
    if version != FORMAT_VERSION {
        return Err(format!("serialized state format {version} is not supported (this FMU reads {FORMAT_VERSION})"));
    }
    let glen = u16_at(10)? as usize;
    let guid = String::from_utf8_lossy(take(12, glen)?).into_owned();
    let plen = u32_at(12 + glen)? as usize;
    let body_end = 16 + glen + plen;
    let crc = u32_at(body_end)?;
    if bytes.len() != body_end + 4 {
        return Err(format!("the serialized state has {} bytes, its header announces {}", bytes.len(), body_end + 4));
    }
    if crc32fast::hash(&bytes[..body_end]) != crc {
        return Err("the serialized state is corrupt (checksum mismatch)".into());
    }
    Ok(Framed { guid, payload: &bytes[16 + glen..body_end] })
}

/// The payload of a well-framed serialized state, found by its lengths only
/// (no checks): for tools that edit a payload and frame it again.
pub fn payload(bytes: &[u8]) -> Option<&[u8]> {
    let glen = u16::from_le_bytes(bytes.get(10..12)?.try_into().ok()?) as usize;
    bytes.get(16 + glen..bytes.len().checked_sub(4)?)
}

#[cfg(test)]
mod tests {
    use super::*;

    const GUID: &str = "{1234}";

    #[test]
    fn round_trip() {
        let blob = frame(GUID, b"payload bytes");
        assert_eq!(blob.len(), 8 + 2 + 2 + GUID.len() + 4 + 13 + 4);
        let f = unframe(&blob).unwrap();
        assert_eq!(f, Framed { guid: GUID.into(), payload: b"payload bytes" });
        assert_eq!(payload(&blob), Some(&b"payload bytes"[..]));
        assert_eq!(unframe(&frame("", b"")).unwrap().payload, b"");
    }

    #[test]
    fn every_flipped_bit_and_every_truncation_is_refused() {
        let blob = frame(GUID, b"some payload");
        for i in 0..blob.len() {
            for bit in 0..8 {
                let mut bad = blob.clone();
                bad[i] ^= 1 << bit;
                assert!(unframe(&bad).is_err(), "bit {bit} of byte {i} flipped was accepted");
            }
        }
        for n in 0..blob.len() {
            assert!(unframe(&blob[..n]).is_err(), "truncated to {n} bytes was accepted");
        }
        let mut longer = blob.clone();
        longer.push(0);
        assert!(unframe(&longer).unwrap_err().contains("its header announces"));
    }

    #[test]
    fn names_the_problem() {
        assert!(unframe(b"").unwrap_err().contains("truncated (0 bytes)"));
        assert!(unframe(b"NOTMAGIC0000").unwrap_err().contains("bad magic"));
        let mut v2 = frame(GUID, b"x");
        v2[8] = 2;
        assert!(unframe(&v2).unwrap_err().contains("format 2 is not supported"));
        let mut corrupt = frame(GUID, b"xyz");
        let n = corrupt.len();
        corrupt[n - 6] ^= 0x40;
        assert_eq!(unframe(&corrupt).unwrap_err(), "the serialized state is corrupt (checksum mismatch)");
        // A huge announced payload length is a truncation, never an overflow.
        let mut huge = frame(GUID, b"");
        let at = 12 + GUID.len();
        huge[at..at + 4].copy_from_slice(&u32::MAX.to_le_bytes());
        assert!(unframe(&huge).unwrap_err().contains("truncated"));
    }
}
