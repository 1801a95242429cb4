#pragma once
// MESSAGE RWBR_TORQUE_CMD PACKING

#include <stdint.h>

#define MAVLINK_MSG_ID_RWBR_TORQUE_CMD 51001


typedef struct __mavlink_rwbr_torque_cmd_t {
 uint64_t state_t_us; /*< [us] Board time of the state sample this command was computed from.*/
 uint32_t boot_id; /*<  Boot id of that state sample.*/
 float tau; /*< [N.m] Wheel torque.*/
} mavlink_rwbr_torque_cmd_t;

#define MAVLINK_MSG_ID_RWBR_TORQUE_CMD_LEN 16
#define MAVLINK_MSG_ID_RWBR_TORQUE_CMD_MIN_LEN 16
#define MAVLINK_MSG_ID_51001_LEN 16
#define MAVLINK_MSG_ID_51001_MIN_LEN 16

#define MAVLINK_MSG_ID_RWBR_TORQUE_CMD_CRC 188
#define MAVLINK_MSG_ID_51001_CRC 188



#if MAVLINK_COMMAND_24BIT
#define MAVLINK_MESSAGE_INFO_RWBR_TORQUE_CMD { \
    51001, \
    "RWBR_TORQUE_CMD", \
    3, \
    {  { "state_t_us", NULL, MAVLINK_TYPE_UINT64_T, 0, 0, offsetof(mavlink_rwbr_torque_cmd_t, state_t_us) }, \
         { "boot_id", NULL, MAVLINK_TYPE_UINT32_T, 0, 8, offsetof(mavlink_rwbr_torque_cmd_t, boot_id) }, \
         { "tau", NULL, MAVLINK_TYPE_FLOAT, 0, 12, offsetof(mavlink_rwbr_torque_cmd_t, tau) }, \
         } \
}
#else
#define MAVLINK_MESSAGE_INFO_RWBR_TORQUE_CMD { \
    "RWBR_TORQUE_CMD", \
    3, \
    {  { "state_t_us", NULL, MAVLINK_TYPE_UINT64_T, 0, 0, offsetof(mavlink_rwbr_torque_cmd_t, state_t_us) }, \
         { "boot_id", NULL, MAVLINK_TYPE_UINT32_T, 0, 8, offsetof(mavlink_rwbr_torque_cmd_t, boot_id) }, \
         { "tau", NULL, MAVLINK_TYPE_FLOAT, 0, 12, offsetof(mavlink_rwbr_torque_cmd_t, tau) }, \
         } \
}
#endif

/**
 * @brief Pack a rwbr_torque_cmd message
 * @param system_id ID of this system
 * @param component_id ID of this component (e.g. 200 for IMU)
 * @param msg The MAVLink message to compress the data into
 *
 * @param state_t_us [us] Board time of the state sample this command was computed from.
 * @param boot_id  Boot id of that state sample.
 * @param tau [N.m] Wheel torque.
 * @return length of the message in bytes (excluding serial stream start sign)
 */
static inline uint16_t mavlink_msg_rwbr_torque_cmd_pack(uint8_t system_id, uint8_t component_id, mavlink_message_t* msg,
                               uint64_t state_t_us, uint32_t boot_id, float tau)
{
#if MAVLINK_NEED_BYTE_SWAP || !MAVLINK_ALIGNED_FIELDS
    char buf[MAVLINK_MSG_ID_RWBR_TORQUE_CMD_LEN];
    _mav_put_uint64_t(buf, 0, state_t_us);
    _mav_put_uint32_t(buf, 8, boot_id);
    _mav_put_float(buf, 12, tau);

        memcpy(_MAV_PAYLOAD_NON_CONST(msg), buf, MAVLINK_MSG_ID_RWBR_TORQUE_CMD_LEN);
#else
    mavlink_rwbr_torque_cmd_t packet;
    packet.state_t_us = state_t_us;
    packet.boot_id = boot_id;
    packet.tau = tau;

        memcpy(_MAV_PAYLOAD_NON_CONST(msg), &packet, MAVLINK_MSG_ID_RWBR_TORQUE_CMD_LEN);
#endif

    msg->msgid = MAVLINK_MSG_ID_RWBR_TORQUE_CMD;
    return mavlink_finalize_message(msg, system_id, component_id, MAVLINK_MSG_ID_RWBR_TORQUE_CMD_MIN_LEN, MAVLINK_MSG_ID_RWBR_TORQUE_CMD_LEN, MAVLINK_MSG_ID_RWBR_TORQUE_CMD_CRC);
}

/**
 * @brief Pack a rwbr_torque_cmd message
 * @param system_id ID of this system
 * @param component_id ID of this component (e.g. 200 for IMU)
 * @param status MAVLink status structure
 * @param msg The MAVLink message to compress the data into
 *
 * @param state_t_us [us] Board time of the state sample this command was computed from.
 * @param boot_id  Boot id of that state sample.
 * @param tau [N.m] Wheel torque.
 * @return length of the message in bytes (excluding serial stream start sign)
 */
static inline uint16_t mavlink_msg_rwbr_torque_cmd_pack_status(uint8_t system_id, uint8_t component_id, mavlink_status_t *_status, mavlink_message_t* msg,
                               uint64_t state_t_us, uint32_t boot_id, float tau)
{
#if MAVLINK_NEED_BYTE_SWAP || !MAVLINK_ALIGNED_FIELDS
    char buf[MAVLINK_MSG_ID_RWBR_TORQUE_CMD_LEN];
    _mav_put_uint64_t(buf, 0, state_t_us);
    _mav_put_uint32_t(buf, 8, boot_id);
    _mav_put_float(buf, 12, tau);

        memcpy(_MAV_PAYLOAD_NON_CONST(msg), buf, MAVLINK_MSG_ID_RWBR_TORQUE_CMD_LEN);
#else
    mavlink_rwbr_torque_cmd_t packet;
    packet.state_t_us = state_t_us;
    packet.boot_id = boot_id;
    packet.tau = tau;

        memcpy(_MAV_PAYLOAD_NON_CONST(msg), &packet, MAVLINK_MSG_ID_RWBR_TORQUE_CMD_LEN);
#endif

    msg->msgid = MAVLINK_MSG_ID_RWBR_TORQUE_CMD;
#if MAVLINK_CRC_EXTRA
    return mavlink_finalize_message_buffer(msg, system_id, component_id, _status, MAVLINK_MSG_ID_RWBR_TORQUE_CMD_MIN_LEN, MAVLINK_MSG_ID_RWBR_TORQUE_CMD_LEN, MAVLINK_MSG_ID_RWBR_TORQUE_CMD_CRC);
#else
    return mavlink_finalize_message_buffer(msg, system_id, component_id, _status, MAVLINK_MSG_ID_RWBR_TORQUE_CMD_MIN_LEN, MAVLINK_MSG_ID_RWBR_TORQUE_CMD_LEN);
#endif
}

/**
 * @brief Pack a rwbr_torque_cmd message on a channel
 * @param system_id ID of this system
 * @param component_id ID of this component (e.g. 200 for IMU)
 * @param chan The MAVLink channel this message will be sent over
 * @param msg The MAVLink message to compress the data into
 * @param state_t_us [us] Board time of the state sample this command was computed from.
 * @param boot_id  Boot id of that state sample.
 * @param tau [N.m] Wheel torque.
 * @return length of the message in bytes (excluding serial stream start sign)
 */
static inline uint16_t mavlink_msg_rwbr_torque_cmd_pack_chan(uint8_t system_id, uint8_t component_id, uint8_t chan,
                               mavlink_message_t* msg,
                                   uint64_t state_t_us,uint32_t boot_id,float tau)
{
#if MAVLINK_NEED_BYTE_SWAP || !MAVLINK_ALIGNED_FIELDS
    char buf[MAVLINK_MSG_ID_RWBR_TORQUE_CMD_LEN];
    _mav_put_uint64_t(buf, 0, state_t_us);
    _mav_put_uint32_t(buf, 8, boot_id);
    _mav_put_float(buf, 12, tau);

        memcpy(_MAV_PAYLOAD_NON_CONST(msg), buf, MAVLINK_MSG_ID_RWBR_TORQUE_CMD_LEN);
#else
    mavlink_rwbr_torque_cmd_t packet;
    packet.state_t_us = state_t_us;
    packet.boot_id = boot_id;
    packet.tau = tau;

        memcpy(_MAV_PAYLOAD_NON_CONST(msg), &packet, MAVLINK_MSG_ID_RWBR_TORQUE_CMD_LEN);
#endif

    msg->msgid = MAVLINK_MSG_ID_RWBR_TORQUE_CMD;
    return mavlink_finalize_message_chan(msg, system_id, component_id, chan, MAVLINK_MSG_ID_RWBR_TORQUE_CMD_MIN_LEN, MAVLINK_MSG_ID_RWBR_TORQUE_CMD_LEN, MAVLINK_MSG_ID_RWBR_TORQUE_CMD_CRC);
}

/**
 * @brief Encode a rwbr_torque_cmd struct
 *
 * @param system_id ID of this system
 * @param component_id ID of this component (e.g. 200 for IMU)
 * @param msg The MAVLink message to compress the data into
 * @param rwbr_torque_cmd C-struct to read the message contents from
 */
static inline uint16_t mavlink_msg_rwbr_torque_cmd_encode(uint8_t system_id, uint8_t component_id, mavlink_message_t* msg, const mavlink_rwbr_torque_cmd_t* rwbr_torque_cmd)
{
    return mavlink_msg_rwbr_torque_cmd_pack(system_id, component_id, msg, rwbr_torque_cmd->state_t_us, rwbr_torque_cmd->boot_id, rwbr_torque_cmd->tau);
}

/**
 * @brief Encode a rwbr_torque_cmd struct on a channel
 *
 * @param system_id ID of this system
 * @param component_id ID of this component (e.g. 200 for IMU)
 * @param chan The MAVLink channel this message will be sent over
 * @param msg The MAVLink message to compress the data into
 * @param rwbr_torque_cmd C-struct to read the message contents from
 */
static inline uint16_t mavlink_msg_rwbr_torque_cmd_encode_chan(uint8_t system_id, uint8_t component_id, uint8_t chan, mavlink_message_t* msg, const mavlink_rwbr_torque_cmd_t* rwbr_torque_cmd)
{
    return mavlink_msg_rwbr_torque_cmd_pack_chan(system_id, component_id, chan, msg, rwbr_torque_cmd->state_t_us, rwbr_torque_cmd->boot_id, rwbr_torque_cmd->tau);
}

/**
 * @brief Encode a rwbr_torque_cmd struct with provided status structure
 *
 * @param system_id ID of this system
 * @param component_id ID of this component (e.g. 200 for IMU)
 * @param status MAVLink status structure
 * @param msg The MAVLink message to compress the data into
 * @param rwbr_torque_cmd C-struct to read the message contents from
 */
static inline uint16_t mavlink_msg_rwbr_torque_cmd_encode_status(uint8_t system_id, uint8_t component_id, mavlink_status_t* _status, mavlink_message_t* msg, const mavlink_rwbr_torque_cmd_t* rwbr_torque_cmd)
{
    return mavlink_msg_rwbr_torque_cmd_pack_status(system_id, component_id, _status, msg,  rwbr_torque_cmd->state_t_us, rwbr_torque_cmd->boot_id, rwbr_torque_cmd->tau);
}

/**
 * @brief Send a rwbr_torque_cmd message
 * @param chan MAVLink channel to send the message
 *
 * @param state_t_us [us] Board time of the state sample this command was computed from.
 * @param boot_id  Boot id of that state sample.
 * @param tau [N.m] Wheel torque.
 */
#ifdef MAVLINK_USE_CONVENIENCE_FUNCTIONS

static inline void mavlink_msg_rwbr_torque_cmd_send(mavlink_channel_t chan, uint64_t state_t_us, uint32_t boot_id, float tau)
{
#if MAVLINK_NEED_BYTE_SWAP || !MAVLINK_ALIGNED_FIELDS
    char buf[MAVLINK_MSG_ID_RWBR_TORQUE_CMD_LEN];
    _mav_put_uint64_t(buf, 0, state_t_us);
    _mav_put_uint32_t(buf, 8, boot_id);
    _mav_put_float(buf, 12, tau);

    _mav_finalize_message_chan_send(chan, MAVLINK_MSG_ID_RWBR_TORQUE_CMD, buf, MAVLINK_MSG_ID_RWBR_TORQUE_CMD_MIN_LEN, MAVLINK_MSG_ID_RWBR_TORQUE_CMD_LEN, MAVLINK_MSG_ID_RWBR_TORQUE_CMD_CRC);
#else
    mavlink_rwbr_torque_cmd_t packet;
    packet.state_t_us = state_t_us;
    packet.boot_id = boot_id;
    packet.tau = tau;

    _mav_finalize_message_chan_send(chan, MAVLINK_MSG_ID_RWBR_TORQUE_CMD, (const char *)&packet, MAVLINK_MSG_ID_RWBR_TORQUE_CMD_MIN_LEN, MAVLINK_MSG_ID_RWBR_TORQUE_CMD_LEN, MAVLINK_MSG_ID_RWBR_TORQUE_CMD_CRC);
#endif
}

/**
 * @brief Send a rwbr_torque_cmd message
 * @param chan MAVLink channel to send the message
 * @param struct The MAVLink struct to serialize
 */
static inline void mavlink_msg_rwbr_torque_cmd_send_struct(mavlink_channel_t chan, const mavlink_rwbr_torque_cmd_t* rwbr_torque_cmd)
{
#if MAVLINK_NEED_BYTE_SWAP || !MAVLINK_ALIGNED_FIELDS
    mavlink_msg_rwbr_torque_cmd_send(chan, rwbr_torque_cmd->state_t_us, rwbr_torque_cmd->boot_id, rwbr_torque_cmd->tau);
#else
    _mav_finalize_message_chan_send(chan, MAVLINK_MSG_ID_RWBR_TORQUE_CMD, (const char *)rwbr_torque_cmd, MAVLINK_MSG_ID_RWBR_TORQUE_CMD_MIN_LEN, MAVLINK_MSG_ID_RWBR_TORQUE_CMD_LEN, MAVLINK_MSG_ID_RWBR_TORQUE_CMD_CRC);
#endif
}

#if MAVLINK_MSG_ID_RWBR_TORQUE_CMD_LEN <= MAVLINK_MAX_PAYLOAD_LEN
/*
  This variant of _send() can be used to save stack space by reusing
  memory from the receive buffer.  The caller provides a
  mavlink_message_t which is the size of a full mavlink message. This
  is usually the receive buffer for the channel, and allows a reply to an
  incoming message with minimum stack space usage.
 */
static inline void mavlink_msg_rwbr_torque_cmd_send_buf(mavlink_message_t *msgbuf, mavlink_channel_t chan,  uint64_t state_t_us, uint32_t boot_id, float tau)
{
#if MAVLINK_NEED_BYTE_SWAP || !MAVLINK_ALIGNED_FIELDS
    char *buf = (char *)msgbuf;
    _mav_put_uint64_t(buf, 0, state_t_us);
    _mav_put_uint32_t(buf, 8, boot_id);
    _mav_put_float(buf, 12, tau);

    _mav_finalize_message_chan_send(chan, MAVLINK_MSG_ID_RWBR_TORQUE_CMD, buf, MAVLINK_MSG_ID_RWBR_TORQUE_CMD_MIN_LEN, MAVLINK_MSG_ID_RWBR_TORQUE_CMD_LEN, MAVLINK_MSG_ID_RWBR_TORQUE_CMD_CRC);
#else
    mavlink_rwbr_torque_cmd_t *packet = (mavlink_rwbr_torque_cmd_t *)msgbuf;
    packet->state_t_us = state_t_us;
    packet->boot_id = boot_id;
    packet->tau = tau;

    _mav_finalize_message_chan_send(chan, MAVLINK_MSG_ID_RWBR_TORQUE_CMD, (const char *)packet, MAVLINK_MSG_ID_RWBR_TORQUE_CMD_MIN_LEN, MAVLINK_MSG_ID_RWBR_TORQUE_CMD_LEN, MAVLINK_MSG_ID_RWBR_TORQUE_CMD_CRC);
#endif
}
#endif

#endif

// MESSAGE RWBR_TORQUE_CMD UNPACKING


/**
 * @brief Get field state_t_us from rwbr_torque_cmd message
 *
 * @return [us] Board time of the state sample this command was computed from.
 */
static inline uint64_t mavlink_msg_rwbr_torque_cmd_get_state_t_us(const mavlink_message_t* msg)
{
    return _MAV_RETURN_uint64_t(msg,  0);
}

/**
 * @brief Get field boot_id from rwbr_torque_cmd message
 *
 * @return  Boot id of that state sample.
 */
static inline uint32_t mavlink_msg_rwbr_torque_cmd_get_boot_id(const mavlink_message_t* msg)
{
    return _MAV_RETURN_uint32_t(msg,  8);
}

/**
 * @brief Get field tau from rwbr_torque_cmd message
 *
 * @return [N.m] Wheel torque.
 */
static inline float mavlink_msg_rwbr_torque_cmd_get_tau(const mavlink_message_t* msg)
{
    return _MAV_RETURN_float(msg,  12);
}

/**
 * @brief Decode a rwbr_torque_cmd message into a struct
 *
 * @param msg The message to decode
 * @param rwbr_torque_cmd C-struct to decode the message contents into
 */
static inline void mavlink_msg_rwbr_torque_cmd_decode(const mavlink_message_t* msg, mavlink_rwbr_torque_cmd_t* rwbr_torque_cmd)
{
#if MAVLINK_NEED_BYTE_SWAP || !MAVLINK_ALIGNED_FIELDS
    rwbr_torque_cmd->state_t_us = mavlink_msg_rwbr_torque_cmd_get_state_t_us(msg);
    rwbr_torque_cmd->boot_id = mavlink_msg_rwbr_torque_cmd_get_boot_id(msg);
    rwbr_torque_cmd->tau = mavlink_msg_rwbr_torque_cmd_get_tau(msg);
#else
        uint8_t len = msg->len < MAVLINK_MSG_ID_RWBR_TORQUE_CMD_LEN? msg->len : MAVLINK_MSG_ID_RWBR_TORQUE_CMD_LEN;
        memset(rwbr_torque_cmd, 0, MAVLINK_MSG_ID_RWBR_TORQUE_CMD_LEN);
    memcpy(rwbr_torque_cmd, _MAV_PAYLOAD(msg), len);
#endif
}
