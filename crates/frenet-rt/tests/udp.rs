//! The datagram protocol: round trips, and every kind of damaged datagram refused.

use frenet_rt::RobotState;
use frenet_rt::udp::*;

#[test]
fn crc32_is_zlibs() {
    // The check value of CRC-32/ISO-HDLC.
    assert_eq!(crc32(b"123456789"), 0xCBF4_3926);
}

#[test]
fn state_and_command_round_trip_and_damage_is_refused() {
    let n = 7;
    let mut st = RobotState::new(n);
    st.seq = 42;
    st.t = 1.25;
    for i in 0..n {
        st.q[i] = i as f64 * 0.1 - 0.3;
        st.q_dot[i] = -(i as f64);
        st.tau[i] = 1e-3 * i as f64;
    }
    let mut buf = vec![0u8; state_len(n)];
    encode_state(&st, &mut buf);
    assert_eq!(&buf[..4], b"FRNS");
    let mut back = RobotState::new(n);
    decode_state(&buf, &mut back).unwrap();
    assert_eq!(back, st);
    let mut bad = buf.clone();
    bad[30] ^= 1;
    assert_eq!(decode_state(&bad, &mut back), Err(DecodeError::Checksum));
    assert!(matches!(
        decode_state(&buf[..buf.len() - 1], &mut back),
        Err(DecodeError::Length(..))
    ));
    let mut six = RobotState::new(6);
    assert!(decode_state(&buf, &mut six).is_err());

    let u: Vec<f64> = (0..n).map(|i| i as f64 * 1.5).collect();
    let mut c = vec![0u8; command_len(n)];
    encode_command(9, Mode::Torque, &u, &mut c);
    let mut u2 = vec![0.0; n];
    assert_eq!(decode_command(&c, &mut u2), Ok((9, Mode::Torque)));
    assert_eq!(u2, u);
    c[0] = b'X';
    assert_eq!(decode_command(&c, &mut u2), Err(DecodeError::Magic));
}

#[test]
fn only_loopback_addresses() {
    assert!(loopback("127.0.0.1:9000").is_ok());
    assert!(loopback("[::1]:9000").is_ok());
    assert!(
        loopback("192.168.1.10:9000")
            .unwrap_err()
            .contains("loopback")
    );
    assert!(loopback("localhost").is_err());
}
