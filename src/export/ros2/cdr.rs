//! CDR, the encoding of ROS 2 messages on the wire and in bags: a 4-byte encapsulation header
//! (`00 01 00 00`: plain CDR, little-endian), then the fields in order, each primitive aligned
//! to its own size counted from the byte after the header; a string is a `uint32` length that
//! counts its closing NUL, the bytes and the NUL; a sequence is a `uint32` count and its
//! elements; a fixed array is its elements alone. The fields are written by `cdr-encoding`
//! through serde, which counts alignment from where it starts: after the header.

use byteorder::LittleEndian;
use serde::{Deserialize, Serialize};

/// The encapsulation header of little-endian plain CDR (`CDR_LE`), which ROS 2 writes.
pub const CDR_LE_HEADER: [u8; 4] = [0x00, 0x01, 0x00, 0x00];

/// Replaces the contents of `buffer` with `message` in CDR: the header, then the fields.
pub fn encode_into<T: Serialize>(message: &T, buffer: &mut Vec<u8>) -> Result<(), String> {
    buffer.clear();
    buffer.extend_from_slice(&CDR_LE_HEADER);
    cdr_encoding::to_writer::<T, LittleEndian, _>(&mut *buffer, message)
        .map_err(|e| format!("CDR encoding: {e}"))
}

/// Reads a message back from its CDR bytes: the little-endian header, then exactly the fields
/// of `T` (trailing bytes beyond the alignment padding of a last field are refused).
pub fn decode<'de, T: Deserialize<'de>>(bytes: &'de [u8]) -> Result<T, String> {
    let Some((header, body)) = bytes.split_first_chunk::<4>() else {
        return Err(format!(
            "a CDR message needs its 4-byte header; this one has {} bytes",
            bytes.len()
        ));
    };
    if *header != CDR_LE_HEADER {
        return Err(format!(
            "the CDR header is {header:02x?}, not little-endian plain CDR {CDR_LE_HEADER:02x?}"
        ));
    }
    let (message, used) = cdr_encoding::from_bytes::<T, LittleEndian>(body)
        .map_err(|e| format!("CDR decoding: {e}"))?;
    // ROS 2 pads a message to a multiple of 4 bytes at most; anything more is not this type.
    if body.len() - used >= 4 {
        return Err(format!(
            "{} bytes left after the message's fields",
            body.len() - used
        ));
    }
    Ok(message)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::export::ros2::msg::{
        Header, JointState, Point, Pose, PoseStamped, Quaternion, Time,
    };

    /// Little-endian bytes of a `u32`, `f64`, for the hand-written expectations.
    fn u32le(v: u32) -> Vec<u8> {
        v.to_le_bytes().to_vec()
    }

    fn f64le(v: f64) -> Vec<u8> {
        v.to_le_bytes().to_vec()
    }

    /// A `geometry_msgs/PoseStamped` in the map frame `"ab"`, byte by byte: the 8-byte
    /// alignment of `position.x` falls after one byte of padding counted from the byte after
    /// the header (offset 15 → 16), where counting from the file's first byte would pad five.
    #[test]
    fn pose_stamped_bytes_are_those_of_ros_2() {
        let message = PoseStamped {
            header: Header {
                stamp: Time {
                    sec: 7,
                    nanosec: 500_000_000,
                },
                frame_id: "ab".to_owned(),
            },
            pose: Pose {
                position: Point {
                    x: 1.5,
                    y: -2.0,
                    z: 0.25,
                },
                orientation: Quaternion {
                    x: 0.0,
                    y: 0.0,
                    z: 0.5,
                    w: 0.75,
                },
            },
        };
        let mut expected = vec![0x00, 0x01, 0x00, 0x00];
        expected.extend(u32le(7)); // stamp.sec (int32), body offset 0
        expected.extend(u32le(500_000_000)); // stamp.nanosec, offset 4
        expected.extend(u32le(3)); // frame_id length with its NUL, offset 8
        expected.extend(b"ab\0"); // offsets 12..15
        expected.push(0); // padding to offset 16
        for v in [1.5, -2.0, 0.25, 0.0, 0.0, 0.5, 0.75] {
            expected.extend(f64le(v));
        }
        let mut bytes = Vec::new();
        encode_into(&message, &mut bytes).unwrap();
        assert_eq!(bytes, expected);
        assert_eq!(bytes.len(), 4 + 16 + 56);
        assert_eq!(decode::<PoseStamped>(&bytes).unwrap(), message);
    }

    /// A `sensor_msgs/JointState` read back by hand, field by field at the offsets CDR puts
    /// them, without the decoder under test.
    #[test]
    fn joint_state_reads_back_by_hand() {
        let message = JointState {
            header: Header {
                stamp: Time { sec: 0, nanosec: 1 },
                frame_id: String::new(),
            },
            name: vec!["RF_knee".to_owned(), "x".to_owned()],
            position: vec![0.5, -1.25],
            velocity: vec![],
            effort: vec![3.0],
        };
        let mut bytes = Vec::new();
        encode_into(&message, &mut bytes).unwrap();
        let body = &bytes[4..];
        let u32_at = |at: usize| u32::from_le_bytes(body[at..at + 4].try_into().unwrap());
        let f64_at = |at: usize| f64::from_le_bytes(body[at..at + 8].try_into().unwrap());
        assert_eq!(&bytes[..4], &CDR_LE_HEADER);
        assert_eq!((u32_at(0), u32_at(4)), (0, 1)); // the stamp
        assert_eq!(u32_at(8), 1); // "" is its NUL alone
        assert_eq!(body[12], 0);
        // 13 → 16: the name sequence's count.
        assert_eq!(u32_at(16), 2);
        assert_eq!(u32_at(20), 8);
        assert_eq!(&body[24..32], b"RF_knee\0");
        assert_eq!(u32_at(32), 2);
        assert_eq!(&body[36..38], b"x\0");
        // 38 → 40: the position count; its doubles at 48 (44 → 48, the 8-byte boundary).
        assert_eq!(u32_at(40), 2);
        assert_eq!((f64_at(48), f64_at(56)), (0.5, -1.25));
        assert_eq!(u32_at(64), 0); // no velocities
        assert_eq!(u32_at(68), 1);
        assert_eq!(f64_at(72), 3.0);
        assert_eq!(body.len(), 80);
        assert_eq!(decode::<JointState>(&bytes).unwrap(), message);
    }

    #[test]
    fn a_foreign_header_or_a_short_message_is_refused() {
        let mut bytes = Vec::new();
        encode_into(&Time { sec: 1, nanosec: 2 }, &mut bytes).unwrap();
        assert_eq!(decode::<Time>(&bytes).unwrap(), Time { sec: 1, nanosec: 2 });
        let mut big_endian = bytes.clone();
        big_endian[1] = 0x00;
        assert!(decode::<Time>(&big_endian).unwrap_err().contains("header"));
        assert!(decode::<Time>(&bytes[..6]).is_err());
        assert!(decode::<Time>(&bytes[..2]).unwrap_err().contains("4-byte"));
        let mut longer = bytes.clone();
        longer.extend([0; 8]);
        assert!(decode::<Time>(&longer).unwrap_err().contains("left"));
    }
}
