//! Protocol v1 of RIG.md: raw frame = type u8 | seq u16 | payload | crc u16, little-endian,
//! CRC-16/MCRF4XX over type..payload, COBS-encoded and terminated by 0x00.

use crc::{Crc, CRC_16_MCRF4XX};

/// Protocol version spoken here.
pub const PROTO_MAJOR: u8 = 1;
/// Minor version.
pub const PROTO_MINOR: u8 = 1;
/// Longest raw frame.
pub const MAX_RAW: usize = 64;

const CRC: Crc<u16> = Crc::<u16>::new(&CRC_16_MCRF4XX);

/// CRC-16/MCRF4XX (poly 0x1021 reflected, init 0xFFFF, check 0x6F91).
pub fn crc16(bytes: &[u8]) -> u16 {
    CRC.checksum(bytes)
}

/// Frame types.
pub mod kind {
    /// Host -> rig handshake.
    pub const HELLO: u8 = 0x01;
    /// Rig -> host handshake answer.
    pub const HELLO_ACK: u8 = 0x02;
    /// Host -> rig command and heartbeat.
    pub const CMD: u8 = 0x10;
    /// Rig -> host telemetry.
    pub const TLM: u8 = 0x20;
    /// Rig -> host status at 10 Hz.
    pub const STATUS: u8 = 0x21;
    /// Rig -> host text.
    pub const LOG: u8 = 0x7E;
    /// Rig -> host rejection.
    pub const NAK: u8 = 0x7F;
}

/// CMD flag bits.
pub mod flags {
    /// Arm the motors.
    pub const ARM: u8 = 1 << 0;
    /// Emergency stop, latched until HELLO.
    pub const ESTOP: u8 = 1 << 1;
}

/// TLM status bits.
pub mod status {
    /// Motors armed.
    pub const ARMED: u8 = 1 << 0;
    /// Watchdog fault latched.
    pub const FAULT_WDT: u8 = 1 << 1;
    /// Angle fault latched.
    pub const FAULT_ANGLE: u8 = 1 << 2;
    /// ESTOP latched.
    pub const FAULT_ESTOP: u8 = 1 << 3;
    /// A pulse was clamped.
    pub const CLAMPED: u8 = 1 << 4;
    /// A bad frame arrived since the last TLM.
    pub const RX_ERR: u8 = 1 << 5;
    /// First telemetry after boot.
    pub const JUST_BOOTED: u8 = 1 << 6;
    /// Arming in progress.
    pub const ARMING: u8 = 1 << 7;
}

/// HELLO (host -> rig).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Hello {
    /// Sequence number, echoed in the ACK.
    pub seq: u16,
    /// Protocol major version.
    pub proto_major: u8,
    /// Protocol minor version.
    pub proto_minor: u8,
    /// Requested watchdog, ms.
    pub watchdog_ms: u16,
    /// Requested telemetry period, us.
    pub tlm_period_us: u16,
    /// Requested angle limit in counts (0 = firmware default).
    pub angle_limit_counts: u32,
    /// The count the angle limit is measured from (protocol 1.1, 19 raw bytes); `None` is the
    /// 1.0 form (15 raw bytes), whose limit counts from the count at boot.
    pub zero_count: Option<i32>,
}

/// HELLO_ACK (rig -> host).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct HelloAck {
    /// Echo of the HELLO's seq.
    pub seq: u16,
    /// Protocol major version.
    pub proto_major: u8,
    /// Protocol minor version.
    pub proto_minor: u8,
    /// Firmware version.
    pub fw_version: u16,
    /// Watchdog in force, ms.
    pub watchdog_ms: u16,
    /// Telemetry period in force, us.
    pub tlm_period_us: u16,
    /// Lowest pulse the firmware outputs, us.
    pub pulse_min_us: u16,
    /// Highest pulse, us.
    pub pulse_max_us: u16,
    /// The off pulse, us.
    pub pulse_off_us: u16,
    /// PWM frequency, Hz.
    pub pwm_hz: u16,
    /// Encoder counts per revolution (4x).
    pub enc_cpr: u32,
    /// 0 = unidirectional ESCs, 1 = 3D.
    pub esc_mode: u8,
    /// Board id.
    pub board_uid: u32,
    /// Angle limit in force, counts.
    pub angle_limit_counts: u32,
}

/// CMD (host -> rig).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Cmd {
    /// Sequence number.
    pub seq: u16,
    /// ARM / ESTOP bits.
    pub flags: u8,
    /// Motor A pulse, us.
    pub pulse_a_us: u16,
    /// Motor B pulse, us.
    pub pulse_b_us: u16,
}

/// TLM (rig -> host).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Tlm {
    /// Sequence number (gaps: lost frames).
    pub seq: u16,
    /// micros() at the sample (wraps).
    pub t_us: u32,
    /// Encoder count, 4x quadrature.
    pub enc_count: i32,
    /// Last valid CMD seq applied.
    pub ack_seq: u16,
    /// Status bits.
    pub status: u8,
    /// Rolling count of bad frames.
    pub rx_err: u8,
}

/// Any decoded frame.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Frame {
    /// HELLO.
    Hello(Hello),
    /// HELLO_ACK.
    HelloAck(HelloAck),
    /// CMD.
    Cmd(Cmd),
    /// TLM.
    Tlm(Tlm),
    /// STATUS (payload kept raw).
    Status {
        /// Sequence number.
        seq: u16,
        /// The 19 payload bytes.
        payload: Vec<u8>,
    },
    /// LOG text.
    Log {
        /// Sequence number.
        seq: u16,
        /// ASCII text.
        text: String,
    },
    /// NAK.
    Nak {
        /// Sequence number of this frame.
        seq: u16,
        /// The rejected frame's seq.
        rejected_seq: u16,
        /// Reason code.
        reason: u8,
    },
}

/// Why a frame was dropped.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum DecodeError {
    /// COBS decoding failed.
    Cobs,
    /// Too short, too long, or the wrong length for its type.
    Length(usize),
    /// CRC mismatch.
    Crc {
        /// In the frame.
        got: u16,
        /// Computed.
        want: u16,
    },
    /// Unknown type byte.
    UnknownType(u8),
    /// CMD with reserved flag bits set.
    ReservedBits(u8),
}

/// Little-endian writer for a raw frame, on the stack (a command goes out every step and
/// must not allocate).
struct Raw {
    bytes: [u8; MAX_RAW + 2],
    len: usize,
}

impl Raw {
    fn new(kind: u8, seq: u16) -> Raw {
        let raw = Raw { bytes: [0; MAX_RAW + 2], len: 0 };
        raw.u8(kind).u16(seq)
    }
    fn bytes(mut self, b: &[u8]) -> Self {
        // Frames are at most MAX_RAW bytes by construction; a longer payload is cut.
        let n = b.len().min(MAX_RAW - self.len);
        self.bytes[self.len..self.len + n].copy_from_slice(&b[..n]);
        self.len += n;
        self
    }
    fn u8(self, x: u8) -> Self {
        self.bytes(&[x])
    }
    fn u16(self, x: u16) -> Self {
        self.bytes(&x.to_le_bytes())
    }
    fn u32(self, x: u32) -> Self {
        self.bytes(&x.to_le_bytes())
    }
    fn i32(self, x: i32) -> Self {
        self.bytes(&x.to_le_bytes())
    }
    fn opt_i32(self, x: Option<i32>) -> Self {
        match x {
            Some(x) => self.i32(x),
            None => self,
        }
    }
    /// Appends the CRC, COBS-encodes into `out` (cleared first), terminates with 0x00.
    fn wire(mut self, out: &mut Vec<u8>) {
        let c = crc16(&self.bytes[..self.len]);
        self.bytes[self.len..self.len + 2].copy_from_slice(&c.to_le_bytes());
        self.len += 2;
        // COBS adds one byte per 254 and one in front.
        let mut encoded = [0u8; MAX_RAW + 2 + (MAX_RAW + 2) / 254 + 2];
        let n = cobs::encode(&self.bytes[..self.len], &mut encoded);
        out.clear();
        out.extend_from_slice(&encoded[..n]);
        out.push(0);
    }
}

impl Frame {
    /// The bytes on the wire (COBS-encoded, 0x00-terminated).
    pub fn encode(&self) -> Vec<u8> {
        let mut out = Vec::with_capacity(MAX_RAW + 4);
        self.encode_into(&mut out);
        out
    }

    /// The bytes on the wire into `out` (cleared first): no allocation once `out` has room.
    pub fn encode_into(&self, out: &mut Vec<u8>) {
        match self {
            Frame::Hello(h) => Raw::new(kind::HELLO, h.seq)
                .u8(h.proto_major)
                .u8(h.proto_minor)
                .u16(h.watchdog_ms)
                .u16(h.tlm_period_us)
                .u32(h.angle_limit_counts)
                .opt_i32(h.zero_count)
                .wire(out),
            Frame::HelloAck(a) => Raw::new(kind::HELLO_ACK, a.seq)
                .u8(a.proto_major)
                .u8(a.proto_minor)
                .u16(a.fw_version)
                .u16(a.watchdog_ms)
                .u16(a.tlm_period_us)
                .u16(a.pulse_min_us)
                .u16(a.pulse_max_us)
                .u16(a.pulse_off_us)
                .u16(a.pwm_hz)
                .u32(a.enc_cpr)
                .u8(a.esc_mode)
                .u32(a.board_uid)
                .u32(a.angle_limit_counts)
                .wire(out),
            Frame::Cmd(c) => Raw::new(kind::CMD, c.seq).u8(c.flags).u16(c.pulse_a_us).u16(c.pulse_b_us).wire(out),
            Frame::Tlm(t) => Raw::new(kind::TLM, t.seq)
                .u32(t.t_us)
                .i32(t.enc_count)
                .u16(t.ack_seq)
                .u8(t.status)
                .u8(t.rx_err)
                .wire(out),
            Frame::Status { seq, payload } => Raw::new(kind::STATUS, *seq).bytes(payload).wire(out),
            Frame::Log { seq, text } => {
                let b = text.as_bytes();
                Raw::new(kind::LOG, *seq).bytes(&b[..b.len().min(48)]).wire(out)
            }
            Frame::Nak { seq, rejected_seq, reason } => {
                Raw::new(kind::NAK, *seq).u16(*rejected_seq).u8(*reason).wire(out)
            }
        }
    }

    /// Decodes one frame from its COBS bytes (without the 0x00 terminator).
    pub fn decode(encoded: &[u8]) -> Result<Frame, DecodeError> {
        if encoded.is_empty() || encoded.len() > MAX_RAW + 2 {
            return Err(DecodeError::Length(encoded.len()));
        }
        let raw = cobs::decode_vec(encoded).map_err(|_| DecodeError::Cobs)?;
        if raw.len() < 5 || raw.len() > MAX_RAW {
            return Err(DecodeError::Length(raw.len()));
        }
        let (body, tail) = raw.split_at(raw.len() - 2);
        let got = u16::from_le_bytes([tail[0], tail[1]]);
        let want = crc16(body);
        if got != want {
            return Err(DecodeError::Crc { got, want });
        }
        let r = Reader { b: body, at: 3 };
        let seq = u16::from_le_bytes([body[1], body[2]]);
        let need = |n: usize| if body.len() == n { Ok(()) } else { Err(DecodeError::Length(raw.len())) };
        match body[0] {
            kind::HELLO => {
                let with_zero = body.len() == 17;
                if !with_zero {
                    need(13)?;
                }
                let mut r = r;
                Ok(Frame::Hello(Hello {
                    seq,
                    proto_major: r.u8(),
                    proto_minor: r.u8(),
                    watchdog_ms: r.u16(),
                    tlm_period_us: r.u16(),
                    angle_limit_counts: r.u32(),
                    zero_count: with_zero.then(|| r.i32()),
                }))
            }
            kind::HELLO_ACK => {
                need(32)?;
                let mut r = r;
                Ok(Frame::HelloAck(HelloAck {
                    seq,
                    proto_major: r.u8(),
                    proto_minor: r.u8(),
                    fw_version: r.u16(),
                    watchdog_ms: r.u16(),
                    tlm_period_us: r.u16(),
                    pulse_min_us: r.u16(),
                    pulse_max_us: r.u16(),
                    pulse_off_us: r.u16(),
                    pwm_hz: r.u16(),
                    enc_cpr: r.u32(),
                    esc_mode: r.u8(),
                    board_uid: r.u32(),
                    angle_limit_counts: r.u32(),
                }))
            }
            kind::CMD => {
                need(8)?;
                let mut r = r;
                let flags = r.u8();
                if flags & !(flags::ARM | flags::ESTOP) != 0 {
                    return Err(DecodeError::ReservedBits(flags));
                }
                Ok(Frame::Cmd(Cmd { seq, flags, pulse_a_us: r.u16(), pulse_b_us: r.u16() }))
            }
            kind::TLM => {
                need(15)?;
                let mut r = r;
                Ok(Frame::Tlm(Tlm {
                    seq,
                    t_us: r.u32(),
                    enc_count: r.u32() as i32,
                    ack_seq: r.u16(),
                    status: r.u8(),
                    rx_err: r.u8(),
                }))
            }
            kind::STATUS => Ok(Frame::Status { seq, payload: body[3..].to_vec() }),
            kind::LOG => Ok(Frame::Log { seq, text: String::from_utf8_lossy(&body[3..]).into_owned() }),
            kind::NAK => {
                need(6)?;
                let mut r = r;
                Ok(Frame::Nak { seq, rejected_seq: r.u16(), reason: r.u8() })
            }
            other => Err(DecodeError::UnknownType(other)),
        }
    }
}

/// Little-endian reader over a length-checked body.
struct Reader<'a> {
    b: &'a [u8],
    at: usize,
}

impl Reader<'_> {
    fn take<const N: usize>(&mut self) -> [u8; N] {
        let mut out = [0u8; N];
        out.copy_from_slice(&self.b[self.at..self.at + N]);
        self.at += N;
        out
    }
    fn u8(&mut self) -> u8 {
        self.take::<1>()[0]
    }
    fn u16(&mut self) -> u16 {
        u16::from_le_bytes(self.take())
    }
    fn u32(&mut self) -> u32 {
        u32::from_le_bytes(self.take())
    }
    fn i32(&mut self) -> i32 {
        i32::from_le_bytes(self.take())
    }
}

/// Splits a byte stream at 0x00 terminators; bytes of an unfinished frame are kept.
#[derive(Debug, Default)]
pub struct Deframer {
    buf: Vec<u8>,
    overflowed: bool,
}

impl Deframer {
    /// Feeds bytes; returns each complete frame's decode result (empty frames skipped).
    pub fn push(&mut self, bytes: &[u8], mut out: impl FnMut(Result<Frame, DecodeError>)) {
        for &b in bytes {
            if b == 0 {
                if self.overflowed {
                    out(Err(DecodeError::Length(self.buf.len())));
                } else if !self.buf.is_empty() {
                    out(Frame::decode(&self.buf));
                }
                self.buf.clear();
                self.overflowed = false;
            } else if self.buf.len() < MAX_RAW + 2 {
                self.buf.push(b);
            } else {
                self.overflowed = true;
            }
        }
    }
}

/// One frame as the traces write it (`cmd seq=12 flags=1 a=1000 b=1000`), appended to `s`.
pub fn describe(f: &Frame, s: &mut String) {
    use std::fmt::Write as _;
    let _ = match f {
        Frame::Hello(h) => write!(
            s,
            "hello seq={} watchdog_ms={} tlm_period_us={} angle_limit={} zero={}",
            h.seq,
            h.watchdog_ms,
            h.tlm_period_us,
            h.angle_limit_counts,
            h.zero_count.map_or("none".into(), |z| z.to_string())
        ),
        Frame::HelloAck(a) => write!(
            s,
            "ack seq={} proto={}.{} watchdog_ms={} tlm_period_us={} angle_limit={} cpr={} off={}",
            a.seq,
            a.proto_major,
            a.proto_minor,
            a.watchdog_ms,
            a.tlm_period_us,
            a.angle_limit_counts,
            a.enc_cpr,
            a.pulse_off_us
        ),
        Frame::Cmd(c) => write!(s, "cmd seq={} flags={} a={} b={}", c.seq, c.flags, c.pulse_a_us, c.pulse_b_us),
        Frame::Tlm(t) => write!(
            s,
            "tlm seq={} t_us={} count={} ack={} status={} rx_err={}",
            t.seq, t.t_us, t.enc_count, t.ack_seq, t.status, t.rx_err
        ),
        other => write!(s, "other {other:?}"),
    };
}
