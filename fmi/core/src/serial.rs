//! Bytes of a serialized FMU state (`fmi2SerializeFMUstate`): a little-endian writer and a
//! checked reader for models, and the glue's versioned envelope around a model's payload.
//!
//! Envelope layout (all integers little-endian):
//!
//! | bytes | field                                                         |
//! |-------|---------------------------------------------------------------|
//! | 8     | magic `b"FMI2STAT"`                                           |
//! | 4     | envelope format version ([`FORMAT_VERSION`])                  |
//! | 4     | the model's state version (`CoSimModel::STATE_VERSION`)       |
//! | 4 + n | GUID: length, then UTF-8 bytes                                |
//! | 8     | payload length p                                              |
//! | 8     | FNV-1a 64 checksum of every byte of the envelope but these 8  |
//! | p     | payload: the glue's part (state machine, experiment, clock), then the model's bytes |
//!
//! Nothing in a state is a pointer, so the bytes restore in any instance of the same FMU
//! (same GUID and state version), in this process or another.

/// First bytes of every serialized state of this glue.
pub const MAGIC: [u8; 8] = *b"FMI2STAT";
/// Version of the envelope and of the glue's part of the payload.
pub const FORMAT_VERSION: u32 = 1;

/// FNV-1a, 64 bit.
pub fn fnv1a64(parts: &[&[u8]]) -> u64 {
    let mut hash: u64 = 0xcbf2_9ce4_8422_2325;
    for part in parts {
        for &byte in *part {
            hash ^= u64::from(byte);
            hash = hash.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
    hash
}

/// Appends little-endian values to a byte vector.
pub struct Writer<'a> {
    out: &'a mut Vec<u8>,
}

impl<'a> Writer<'a> {
    pub fn new(out: &'a mut Vec<u8>) -> Self {
        Writer { out }
    }
    pub fn u8(&mut self, v: u8) {
        self.out.push(v);
    }
    pub fn bool(&mut self, v: bool) {
        self.out.push(u8::from(v));
    }
    pub fn u32(&mut self, v: u32) {
        self.out.extend_from_slice(&v.to_le_bytes());
    }
    pub fn u64(&mut self, v: u64) {
        self.out.extend_from_slice(&v.to_le_bytes());
    }
    /// Bit pattern of `v`, so NaN payloads, -0.0 and infinities survive.
    pub fn f64(&mut self, v: f64) {
        self.u64(v.to_bits());
    }
    pub fn f64s(&mut self, vs: &[f64]) {
        for &v in vs {
            self.f64(v);
        }
    }
    pub fn option_f64(&mut self, v: Option<f64>) {
        self.bool(v.is_some());
        self.f64(v.unwrap_or(0.0));
    }
    pub fn bytes(&mut self, v: &[u8]) {
        self.out.extend_from_slice(v);
    }
}

/// Reads what a [`Writer`] wrote; every failure names the field being read.
pub struct Reader<'a> {
    bytes: &'a [u8],
    at: usize,
}

impl<'a> Reader<'a> {
    pub fn new(bytes: &'a [u8]) -> Self {
        Reader { bytes, at: 0 }
    }

    pub fn position(&self) -> usize {
        self.at
    }

    pub fn take(&mut self, n: usize, what: &str) -> Result<&'a [u8], String> {
        let rest = self.bytes.len() - self.at;
        if n > rest {
            return Err(format!(
                "truncated: {what} needs {n} bytes at offset {}, only {rest} left",
                self.at
            ));
        }
        let slice = &self.bytes[self.at..self.at + n];
        self.at += n;
        Ok(slice)
    }

    fn array<const K: usize>(&mut self, what: &str) -> Result<[u8; K], String> {
        Ok(self.take(K, what)?.try_into().expect("K bytes"))
    }

    pub fn u8(&mut self, what: &str) -> Result<u8, String> {
        Ok(self.array::<1>(what)?[0])
    }
    pub fn bool(&mut self, what: &str) -> Result<bool, String> {
        match self.u8(what)? {
            0 => Ok(false),
            1 => Ok(true),
            other => Err(format!("{what} = {other} is not a boolean (0 or 1)")),
        }
    }
    pub fn u32(&mut self, what: &str) -> Result<u32, String> {
        Ok(u32::from_le_bytes(self.array(what)?))
    }
    pub fn u64(&mut self, what: &str) -> Result<u64, String> {
        Ok(u64::from_le_bytes(self.array(what)?))
    }
    pub fn f64(&mut self, what: &str) -> Result<f64, String> {
        Ok(f64::from_bits(self.u64(what)?))
    }
    pub fn f64s<const K: usize>(&mut self, what: &str) -> Result<[f64; K], String> {
        let mut out = [0.0; K];
        for v in &mut out {
            *v = self.f64(what)?;
        }
        Ok(out)
    }
    pub fn option_f64(&mut self, what: &str) -> Result<Option<f64>, String> {
        let present = self.bool(what)?;
        let value = self.f64(what)?;
        Ok(present.then_some(value))
    }

    /// Everything has been read: trailing bytes are an error.
    pub fn finish(&self, what: &str) -> Result<(), String> {
        let rest = self.bytes.len() - self.at;
        if rest == 0 {
            Ok(())
        } else {
            Err(format!(
                "{rest} unexpected bytes after the end of {what} at offset {}",
                self.at
            ))
        }
    }
}

/// Wraps `payload` in the envelope for the model with `guid` and `state_version`.
pub fn seal(guid: &str, state_version: u32, payload: &[u8]) -> Vec<u8> {
    let mut out = Vec::with_capacity(payload.len() + guid.len() + 40);
    let mut w = Writer::new(&mut out);
    w.bytes(&MAGIC);
    w.u32(FORMAT_VERSION);
    w.u32(state_version);
    w.u32(guid.len() as u32);
    w.bytes(guid.as_bytes());
    w.u64(payload.len() as u64);
    let checksum_at = out.len();
    let checksum = fnv1a64(&[&out, payload]);
    out.extend_from_slice(&checksum.to_le_bytes());
    out.extend_from_slice(payload);
    debug_assert_eq!(checksum_at + 8 + payload.len(), out.len());
    out
}

/// Checks the envelope of `bytes` (magic, versions, GUID, length, checksum) and returns the
/// payload; `Err` says why the bytes are not a state of this model.
pub fn open<'a>(bytes: &'a [u8], guid: &str, state_version: u32) -> Result<&'a [u8], String> {
    let mut r = Reader::new(bytes);
    let magic = r.take(MAGIC.len(), "the magic number").map_err(|_| {
        format!(
            "{} bytes are too short to be a serialized FMU state",
            bytes.len()
        )
    })?;
    if magic != MAGIC {
        return Err(format!(
            "not a serialized FMU state of this FMU: the bytes start with {magic:02x?}, not \
             with the magic {MAGIC:02x?} (\"FMI2STAT\")"
        ));
    }
    let format = r.u32("the format version")?;
    if format != FORMAT_VERSION {
        return Err(format!(
            "serialization format version {format} is not supported (this FMU reads version \
             {FORMAT_VERSION})"
        ));
    }
    let version = r.u32("the model's state version")?;
    let guid_len = r.u32("the GUID length")? as usize;
    let stored_guid = r.take(guid_len, "the GUID")?;
    let payload_len = r.u64("the payload length")?;
    let header_end = r.position();
    let checksum = r.u64("the checksum")?;
    let rest = bytes.len() - r.position();
    if payload_len != rest as u64 {
        return Err(format!(
            "size = {} bytes does not match the header: {} header bytes plus a payload of \
             {payload_len} bytes (truncated or padded?)",
            bytes.len(),
            r.position()
        ));
    }
    let payload = &bytes[r.position()..];
    let computed = fnv1a64(&[&bytes[..header_end], payload]);
    if computed != checksum {
        return Err(format!(
            "checksum mismatch (stored {checksum:#018x}, computed {computed:#018x}): the \
             bytes are corrupted"
        ));
    }
    if stored_guid != guid.as_bytes() {
        return Err(format!(
            "the state was saved by an FMU with GUID \"{}\", this FMU's GUID is \"{guid}\" \
             (another FMU or another version)",
            String::from_utf8_lossy(stored_guid)
        ));
    }
    if version != state_version {
        return Err(format!(
            "model state version {version} is not supported (this build writes and reads \
             version {state_version})"
        ));
    }
    Ok(payload)
}
