#pragma once
// MESSAGE RWBR_STATE PACKING

#include <stdint.h>

#define MAVLINK_MSG_ID_RWBR_STATE 51000


typedef struct __mavlink_rwbr_state_t {
 uint64_t t_us; /*< [us] Board time of the sample since boot.*/
 uint32_t boot_id; /*<  Random id of this boot of the board.*/
 float phi; /*< [rad] Roll angle.*/
 float phi_dot; /*< [rad/s] Roll rate.*/
 float theta; /*< [rad] Reaction wheel angle.*/
 float theta_dot; /*< [rad/s] Reaction wheel speed.*/
 float tau_applied; /*< [N.m] Wheel torque being applied.*/
 uint8_t flags; /*<  Bit 0: running (off the stand); bit 1: watchdog zeroed the torque; bit 2: controller split.*/
} mavlink_rwbr_state_t;

#define MAVLINK_MSG_ID_RWBR_STATE_LEN 33
#define MAVLINK_MSG_ID_RWBR_STATE_MIN_LEN 33
#define MAVLINK_MSG_ID_51000_LEN 33
#define MAVLINK_MSG_ID_51000_MIN_LEN 33

#define MAVLINK_MSG_ID_RWBR_STATE_CRC 27
#define MAVLINK_MSG_ID_51000_CRC 27



#if MAVLINK_COMMAND_24BIT
#define MAVLINK_MESSAGE_INFO_RWBR_STATE { \
    51000, \
    "RWBR_STATE", \
    8, \
    {  { "t_us", NULL, MAVLINK_TYPE_UINT64_T, 0, 0, offsetof(mavlink_rwbr_state_t, t_us) }, \
         { "boot_id", NULL, MAVLINK_TYPE_UINT32_T, 0, 8, offsetof(mavlink_rwbr_state_t, boot_id) }, \
         { "phi", NULL, MAVLINK_TYPE_FLOAT, 0, 12, offsetof(mavlink_rwbr_state_t, phi) }, \
         { "phi_dot", NULL, MAVLINK_TYPE_FLOAT, 0, 16, offsetof(mavlink_rwbr_state_t, phi_dot) }, \
         { "theta", NULL, MAVLINK_TYPE_FLOAT, 0, 20, offsetof(mavlink_rwbr_state_t, theta) }, \
         { "theta_dot", NULL, MAVLINK_TYPE_FLOAT, 0, 24, offsetof(mavlink_rwbr_state_t, theta_dot) }, \
         { "tau_applied", NULL, MAVLINK_TYPE_FLOAT, 0, 28, offsetof(mavlink_rwbr_state_t, tau_applied) }, \
         { "flags", NULL, MAVLINK_TYPE_UINT8_T, 0, 32, offsetof(mavlink_rwbr_state_t, flags) }, \
         } \
}
#else
#define MAVLINK_MESSAGE_INFO_RWBR_STATE { \
    "RWBR_STATE", \
    8, \
    {  { "t_us", NULL, MAVLINK_TYPE_UINT64_T, 0, 0, offsetof(mavlink_rwbr_state_t, t_us) }, \
         { "boot_id", NULL, MAVLINK_TYPE_UINT32_T, 0, 8, offsetof(mavlink_rwbr_state_t, boot_id) }, \
         { "phi", NULL, MAVLINK_TYPE_FLOAT, 0, 12, offsetof(mavlink_rwbr_state_t, phi) }, \
         { "phi_dot", NULL, MAVLINK_TYPE_FLOAT, 0, 16, offsetof(mavlink_rwbr_state_t, phi_dot) }, \
         { "theta", NULL, MAVLINK_TYPE_FLOAT, 0, 20, offsetof(mavlink_rwbr_state_t, theta) }, \
         { "theta_dot", NULL, MAVLINK_TYPE_FLOAT, 0, 24, offsetof(mavlink_rwbr_state_t, theta_dot) }, \
         { "tau_applied", NULL, MAVLINK_TYPE_FLOAT, 0, 28, offsetof(mavlink_rwbr_state_t, tau_applied) }, \
         { "flags", NULL, MAVLINK_TYPE_UINT8_T, 0, 32, offsetof(mavlink_rwbr_state_t, flags) }, \
         } \
}
#endif

/**
 * @brief Pack a rwbr_state message
 * @param system_id ID of this system
 * @param component_id ID of this component (e.g. 200 for IMU)
 * @param msg The MAVLink message to compress the data into
 *
 * @param t_us [us] Board time of the sample since boot.
 * @param boot_id  Random id of this boot of the board.
 * @param phi [rad] Roll angle.
 * @param phi_dot [rad/s] Roll rate.
 * @param theta [rad] Reaction wheel angle.
 * @param theta_dot [rad/s] Reaction wheel speed.
 * @param tau_applied [N.m] Wheel torque being applied.
 * @param flags  Bit 0: running (off the stand); bit 1: watchdog zeroed the torque; bit 2: controller split.
 * @return length of the message in bytes (excluding serial stream start sign)
 */
static inline uint16_t mavlink_msg_rwbr_state_pack(uint8_t system_id, uint8_t component_id, mavlink_message_t* msg,
                               uint64_t t_us, uint32_t boot_id, float phi, float phi_dot, float theta, float theta_dot, float tau_applied, uint8_t flags)
{
#if MAVLINK_NEED_BYTE_SWAP || !MAVLINK_ALIGNED_FIELDS
    char buf[MAVLINK_MSG_ID_RWBR_STATE_LEN];
    _mav_put_uint64_t(buf, 0, t_us);
    _mav_put_uint32_t(buf, 8, boot_id);
    _mav_put_float(buf, 12, phi);
    _mav_put_float(buf, 16, phi_dot);
    _mav_put_float(buf, 20, theta);
    _mav_put_float(buf, 24, theta_dot);
    _mav_put_float(buf, 28, tau_applied);
    _mav_put_uint8_t(buf, 32, flags);

        memcpy(_MAV_PAYLOAD_NON_CONST(msg), buf, MAVLINK_MSG_ID_RWBR_STATE_LEN);
#else
    mavlink_rwbr_state_t packet;
    packet.t_us = t_us;
    packet.boot_id = boot_id;
    packet.phi = phi;
    packet.phi_dot = phi_dot;
    packet.theta = theta;
    packet.theta_dot = theta_dot;
    packet.tau_applied = tau_applied;
    packet.flags = flags;

        memcpy(_MAV_PAYLOAD_NON_CONST(msg), &packet, MAVLINK_MSG_ID_RWBR_STATE_LEN);
#endif

    msg->msgid = MAVLINK_MSG_ID_RWBR_STATE;
    return mavlink_finalize_message(msg, system_id, component_id, MAVLINK_MSG_ID_RWBR_STATE_MIN_LEN, MAVLINK_MSG_ID_RWBR_STATE_LEN, MAVLINK_MSG_ID_RWBR_STATE_CRC);
}

/**
 * @brief Pack a rwbr_state message
 * @param system_id ID of this system
 * @param component_id ID of this component (e.g. 200 for IMU)
 * @param status MAVLink status structure
 * @param msg The MAVLink message to compress the data into
 *
 * @param t_us [us] Board time of the sample since boot.
 * @param boot_id  Random id of this boot of the board.
 * @param phi [rad] Roll angle.
 * @param phi_dot [rad/s] Roll rate.
 * @param theta [rad] Reaction wheel angle.
 * @param theta_dot [rad/s] Reaction wheel speed.
 * @param tau_applied [N.m] Wheel torque being applied.
 * @param flags  Bit 0: running (off the stand); bit 1: watchdog zeroed the torque; bit 2: controller split.
 * @return length of the message in bytes (excluding serial stream start sign)
 */
static inline uint16_t mavlink_msg_rwbr_state_pack_status(uint8_t system_id, uint8_t component_id, mavlink_status_t *_status, mavlink_message_t* msg,
                               uint64_t t_us, uint32_t boot_id, float phi, float phi_dot, float theta, float theta_dot, float tau_applied, uint8_t flags)
{
#if MAVLINK_NEED_BYTE_SWAP || !MAVLINK_ALIGNED_FIELDS
    char buf[MAVLINK_MSG_ID_RWBR_STATE_LEN];
    _mav_put_uint64_t(buf, 0, t_us);
    _mav_put_uint32_t(buf, 8, boot_id);
    _mav_put_float(buf, 12, phi);
    _mav_put_float(buf, 16, phi_dot);
    _mav_put_float(buf, 20, theta);
    _mav_put_float(buf, 24, theta_dot);
    _mav_put_float(buf, 28, tau_applied);
    _mav_put_uint8_t(buf, 32, flags);

        memcpy(_MAV_PAYLOAD_NON_CONST(msg), buf, MAVLINK_MSG_ID_RWBR_STATE_LEN);
#else
    mavlink_rwbr_state_t packet;
    packet.t_us = t_us;
    packet.boot_id = boot_id;
    packet.phi = phi;
    packet.phi_dot = phi_dot;
    packet.theta = theta;
    packet.theta_dot = theta_dot;
    packet.tau_applied = tau_applied;
    packet.flags = flags;

        memcpy(_MAV_PAYLOAD_NON_CONST(msg), &packet, MAVLINK_MSG_ID_RWBR_STATE_LEN);
#endif

    msg->msgid = MAVLINK_MSG_ID_RWBR_STATE;
#if MAVLINK_CRC_EXTRA
    return mavlink_finalize_message_buffer(msg, system_id, component_id, _status, MAVLINK_MSG_ID_RWBR_STATE_MIN_LEN, MAVLINK_MSG_ID_RWBR_STATE_LEN, MAVLINK_MSG_ID_RWBR_STATE_CRC);
#else
    return mavlink_finalize_message_buffer(msg, system_id, component_id, _status, MAVLINK_MSG_ID_RWBR_STATE_MIN_LEN, MAVLINK_MSG_ID_RWBR_STATE_LEN);
#endif
}

/**
 * @brief Pack a rwbr_state message on a channel
 * @param system_id ID of this system
 * @param component_id ID of this component (e.g. 200 for IMU)
 * @param chan The MAVLink channel this message will be sent over
 * @param msg The MAVLink message to compress the data into
 * @param t_us [us] Board time of the sample since boot.
 * @param boot_id  Random id of this boot of the board.
 * @param phi [rad] Roll angle.
 * @param phi_dot [rad/s] Roll rate.
 * @param theta [rad] Reaction wheel angle.
 * @param theta_dot [rad/s] Reaction wheel speed.
 * @param tau_applied [N.m] Wheel torque being applied.
 * @param flags  Bit 0: running (off the stand); bit 1: watchdog zeroed the torque; bit 2: controller split.
 * @return length of the message in bytes (excluding serial stream start sign)
 */
static inline uint16_t mavlink_msg_rwbr_state_pack_chan(uint8_t system_id, uint8_t component_id, uint8_t chan,
                               mavlink_message_t* msg,
                                   uint64_t t_us,uint32_t boot_id,float phi,float phi_dot,float theta,float theta_dot,float tau_applied,uint8_t flags)
{
#if MAVLINK_NEED_BYTE_SWAP || !MAVLINK_ALIGNED_FIELDS
    char buf[MAVLINK_MSG_ID_RWBR_STATE_LEN];
    _mav_put_uint64_t(buf, 0, t_us);
    _mav_put_uint32_t(buf, 8, boot_id);
    _mav_put_float(buf, 12, phi);
    _mav_put_float(buf, 16, phi_dot);
    _mav_put_float(buf, 20, theta);
    _mav_put_float(buf, 24, theta_dot);
    _mav_put_float(buf, 28, tau_applied);
    _mav_put_uint8_t(buf, 32, flags);

        memcpy(_MAV_PAYLOAD_NON_CONST(msg), buf, MAVLINK_MSG_ID_RWBR_STATE_LEN);
#else
    mavlink_rwbr_state_t packet;
    packet.t_us = t_us;
    packet.boot_id = boot_id;
    packet.phi = phi;
    packet.phi_dot = phi_dot;
    packet.theta = theta;
    packet.theta_dot = theta_dot;
    packet.tau_applied = tau_applied;
    packet.flags = flags;

        memcpy(_MAV_PAYLOAD_NON_CONST(msg), &packet, MAVLINK_MSG_ID_RWBR_STATE_LEN);
#endif

    msg->msgid = MAVLINK_MSG_ID_RWBR_STATE;
    return mavlink_finalize_message_chan(msg, system_id, component_id, chan, MAVLINK_MSG_ID_RWBR_STATE_MIN_LEN, MAVLINK_MSG_ID_RWBR_STATE_LEN, MAVLINK_MSG_ID_RWBR_STATE_CRC);
}

/**
 * @brief Encode a rwbr_state struct
 *
 * @param system_id ID of this system
 * @param component_id ID of this component (e.g. 200 for IMU)
 * @param msg The MAVLink message to compress the data into
 * @param rwbr_state C-struct to read the message contents from
 */
static inline uint16_t mavlink_msg_rwbr_state_encode(uint8_t system_id, uint8_t component_id, mavlink_message_t* msg, const mavlink_rwbr_state_t* rwbr_state)
{
    return mavlink_msg_rwbr_state_pack(system_id, component_id, msg, rwbr_state->t_us, rwbr_state->boot_id, rwbr_state->phi, rwbr_state->phi_dot, rwbr_state->theta, rwbr_state->theta_dot, rwbr_state->tau_applied, rwbr_state->flags);
}

/**
 * @brief Encode a rwbr_state struct on a channel
 *
 * @param system_id ID of this system
 * @param component_id ID of this component (e.g. 200 for IMU)
 * @param chan The MAVLink channel this message will be sent over
 * @param msg The MAVLink message to compress the data into
 * @param rwbr_state C-struct to read the message contents from
 */
static inline uint16_t mavlink_msg_rwbr_state_encode_chan(uint8_t system_id, uint8_t component_id, uint8_t chan, mavlink_message_t* msg, const mavlink_rwbr_state_t* rwbr_state)
{
    return mavlink_msg_rwbr_state_pack_chan(system_id, component_id, chan, msg, rwbr_state->t_us, rwbr_state->boot_id, rwbr_state->phi, rwbr_state->phi_dot, rwbr_state->theta, rwbr_state->theta_dot, rwbr_state->tau_applied, rwbr_state->flags);
}

/**
 * @brief Encode a rwbr_state struct with provided status structure
 *
 * @param system_id ID of this system
 * @param component_id ID of this component (e.g. 200 for IMU)
 * @param status MAVLink status structure
 * @param msg The MAVLink message to compress the data into
 * @param rwbr_state C-struct to read the message contents from
 */
static inline uint16_t mavlink_msg_rwbr_state_encode_status(uint8_t system_id, uint8_t component_id, mavlink_status_t* _status, mavlink_message_t* msg, const mavlink_rwbr_state_t* rwbr_state)
{
    return mavlink_msg_rwbr_state_pack_status(system_id, component_id, _status, msg,  rwbr_state->t_us, rwbr_state->boot_id, rwbr_state->phi, rwbr_state->phi_dot, rwbr_state->theta, rwbr_state->theta_dot, rwbr_state->tau_applied, rwbr_state->flags);
}

/**
 * @brief Send a rwbr_state message
 * @param chan MAVLink channel to send the message
 *
 * @param t_us [us] Board time of the sample since boot.
 * @param boot_id  Random id of this boot of the board.
 * @param phi [rad] Roll angle.
 * @param phi_dot [rad/s] Roll rate.
 * @param theta [rad] Reaction wheel angle.
 * @param theta_dot [rad/s] Reaction wheel speed.
 * @param tau_applied [N.m] Wheel torque being applied.
 * @param flags  Bit 0: running (off the stand); bit 1: watchdog zeroed the torque; bit 2: controller split.
 */
#ifdef MAVLINK_USE_CONVENIENCE_FUNCTIONS

static inline void mavlink_msg_rwbr_state_send(mavlink_channel_t chan, uint64_t t_us, uint32_t boot_id, float phi, float phi_dot, float theta, float theta_dot, float tau_applied, uint8_t flags)
{
#if MAVLINK_NEED_BYTE_SWAP || !MAVLINK_ALIGNED_FIELDS
    char buf[MAVLINK_MSG_ID_RWBR_STATE_LEN];
    _mav_put_uint64_t(buf, 0, t_us);
    _mav_put_uint32_t(buf, 8, boot_id);
    _mav_put_float(buf, 12, phi);
    _mav_put_float(buf, 16, phi_dot);
    _mav_put_float(buf, 20, theta);
    _mav_put_float(buf, 24, theta_dot);
    _mav_put_float(buf, 28, tau_applied);
    _mav_put_uint8_t(buf, 32, flags);

    _mav_finalize_message_chan_send(chan, MAVLINK_MSG_ID_RWBR_STATE, buf, MAVLINK_MSG_ID_RWBR_STATE_MIN_LEN, MAVLINK_MSG_ID_RWBR_STATE_LEN, MAVLINK_MSG_ID_RWBR_STATE_CRC);
#else
    mavlink_rwbr_state_t packet;
    packet.t_us = t_us;
    packet.boot_id = boot_id;
    packet.phi = phi;
    packet.phi_dot = phi_dot;
    packet.theta = theta;
    packet.theta_dot = theta_dot;
    packet.tau_applied = tau_applied;
    packet.flags = flags;

    _mav_finalize_message_chan_send(chan, MAVLINK_MSG_ID_RWBR_STATE, (const char *)&packet, MAVLINK_MSG_ID_RWBR_STATE_MIN_LEN, MAVLINK_MSG_ID_RWBR_STATE_LEN, MAVLINK_MSG_ID_RWBR_STATE_CRC);
#endif
}

/**
 * @brief Send a rwbr_state message
 * @param chan MAVLink channel to send the message
 * @param struct The MAVLink struct to serialize
 */
static inline void mavlink_msg_rwbr_state_send_struct(mavlink_channel_t chan, const mavlink_rwbr_state_t* rwbr_state)
{
#if MAVLINK_NEED_BYTE_SWAP || !MAVLINK_ALIGNED_FIELDS
    mavlink_msg_rwbr_state_send(chan, rwbr_state->t_us, rwbr_state->boot_id, rwbr_state->phi, rwbr_state->phi_dot, rwbr_state->theta, rwbr_state->theta_dot, rwbr_state->tau_applied, rwbr_state->flags);
#else
    _mav_finalize_message_chan_send(chan, MAVLINK_MSG_ID_RWBR_STATE, (const char *)rwbr_state, MAVLINK_MSG_ID_RWBR_STATE_MIN_LEN, MAVLINK_MSG_ID_RWBR_STATE_LEN, MAVLINK_MSG_ID_RWBR_STATE_CRC);
#endif
}

#if MAVLINK_MSG_ID_RWBR_STATE_LEN <= MAVLINK_MAX_PAYLOAD_LEN
/*
  This variant of _send() can be used to save stack space by reusing
  memory from the receive buffer.  The caller provides a
  mavlink_message_t which is the size of a full mavlink message. This
  is usually the receive buffer for the channel, and allows a reply to an
  incoming message with minimum stack space usage.
 */
static inline void mavlink_msg_rwbr_state_send_buf(mavlink_message_t *msgbuf, mavlink_channel_t chan,  uint64_t t_us, uint32_t boot_id, float phi, float phi_dot, float theta, float theta_dot, float tau_applied, uint8_t flags)
{
#if MAVLINK_NEED_BYTE_SWAP || !MAVLINK_ALIGNED_FIELDS
    char *buf = (char *)msgbuf;
    _mav_put_uint64_t(buf, 0, t_us);
    _mav_put_uint32_t(buf, 8, boot_id);
    _mav_put_float(buf, 12, phi);
    _mav_put_float(buf, 16, phi_dot);
    _mav_put_float(buf, 20, theta);
    _mav_put_float(buf, 24, theta_dot);
    _mav_put_float(buf, 28, tau_applied);
    _mav_put_uint8_t(buf, 32, flags);

    _mav_finalize_message_chan_send(chan, MAVLINK_MSG_ID_RWBR_STATE, buf, MAVLINK_MSG_ID_RWBR_STATE_MIN_LEN, MAVLINK_MSG_ID_RWBR_STATE_LEN, MAVLINK_MSG_ID_RWBR_STATE_CRC);
#else
    mavlink_rwbr_state_t *packet = (mavlink_rwbr_state_t *)msgbuf;
    packet->t_us = t_us;
    packet->boot_id = boot_id;
    packet->phi = phi;
    packet->phi_dot = phi_dot;
    packet->theta = theta;
    packet->theta_dot = theta_dot;
    packet->tau_applied = tau_applied;
    packet->flags = flags;

    _mav_finalize_message_chan_send(chan, MAVLINK_MSG_ID_RWBR_STATE, (const char *)packet, MAVLINK_MSG_ID_RWBR_STATE_MIN_LEN, MAVLINK_MSG_ID_RWBR_STATE_LEN, MAVLINK_MSG_ID_RWBR_STATE_CRC);
#endif
}
#endif

#endif

// MESSAGE RWBR_STATE UNPACKING


/**
 * @brief Get field t_us from rwbr_state message
 *
 * @return [us] Board time of the sample since boot.
 */
static inline uint64_t mavlink_msg_rwbr_state_get_t_us(const mavlink_message_t* msg)
{
    return _MAV_RETURN_uint64_t(msg,  0);
}

/**
 * @brief Get field boot_id from rwbr_state message
 *
 * @return  Random id of this boot of the board.
 */
static inline uint32_t mavlink_msg_rwbr_state_get_boot_id(const mavlink_message_t* msg)
{
    return _MAV_RETURN_uint32_t(msg,  8);
}

/**
 * @brief Get field phi from rwbr_state message
 *
 * @return [rad] Roll angle.
 */
static inline float mavlink_msg_rwbr_state_get_phi(const mavlink_message_t* msg)
{
    return _MAV_RETURN_float(msg,  12);
}

/**
 * @brief Get field phi_dot from rwbr_state message
 *
 * @return [rad/s] Roll rate.
 */
static inline float mavlink_msg_rwbr_state_get_phi_dot(const mavlink_message_t* msg)
{
    return _MAV_RETURN_float(msg,  16);
}

/**
 * @brief Get field theta from rwbr_state message
 *
 * @return [rad] Reaction wheel angle.
 */
static inline float mavlink_msg_rwbr_state_get_theta(const mavlink_message_t* msg)
{
    return _MAV_RETURN_float(msg,  20);
}

/**
 * @brief Get field theta_dot from rwbr_state message
 *
 * @return [rad/s] Reaction wheel speed.
 */
static inline float mavlink_msg_rwbr_state_get_theta_dot(const mavlink_message_t* msg)
{
    return _MAV_RETURN_float(msg,  24);
}

/**
 * @brief Get field tau_applied from rwbr_state message
 *
 * @return [N.m] Wheel torque being applied.
 */
static inline float mavlink_msg_rwbr_state_get_tau_applied(const mavlink_message_t* msg)
{
    return _MAV_RETURN_float(msg,  28);
}

/**
 * @brief Get field flags from rwbr_state message
 *
 * @return  Bit 0: running (off the stand); bit 1: watchdog zeroed the torque; bit 2: controller split.
 */
static inline uint8_t mavlink_msg_rwbr_state_get_flags(const mavlink_message_t* msg)
{
    return _MAV_RETURN_uint8_t(msg,  32);
}

/**
 * @brief Decode a rwbr_state message into a struct
 *
 * @param msg The message to decode
 * @param rwbr_state C-struct to decode the message contents into
 */
static inline void mavlink_msg_rwbr_state_decode(const mavlink_message_t* msg, mavlink_rwbr_state_t* rwbr_state)
{
#if MAVLINK_NEED_BYTE_SWAP || !MAVLINK_ALIGNED_FIELDS
    rwbr_state->t_us = mavlink_msg_rwbr_state_get_t_us(msg);
    rwbr_state->boot_id = mavlink_msg_rwbr_state_get_boot_id(msg);
    rwbr_state->phi = mavlink_msg_rwbr_state_get_phi(msg);
    rwbr_state->phi_dot = mavlink_msg_rwbr_state_get_phi_dot(msg);
    rwbr_state->theta = mavlink_msg_rwbr_state_get_theta(msg);
    rwbr_state->theta_dot = mavlink_msg_rwbr_state_get_theta_dot(msg);
    rwbr_state->tau_applied = mavlink_msg_rwbr_state_get_tau_applied(msg);
    rwbr_state->flags = mavlink_msg_rwbr_state_get_flags(msg);
#else
        uint8_t len = msg->len < MAVLINK_MSG_ID_RWBR_STATE_LEN? msg->len : MAVLINK_MSG_ID_RWBR_STATE_LEN;
        memset(rwbr_state, 0, MAVLINK_MSG_ID_RWBR_STATE_LEN);
    memcpy(rwbr_state, _MAV_PAYLOAD(msg), len);
#endif
}
