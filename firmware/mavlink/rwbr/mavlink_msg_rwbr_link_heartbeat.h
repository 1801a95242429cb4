#pragma once
// MESSAGE RWBR_LINK_HEARTBEAT PACKING

#include <stdint.h>

#define MAVLINK_MSG_ID_RWBR_LINK_HEARTBEAT 51004


typedef struct __mavlink_rwbr_link_heartbeat_t {
 uint64_t t_us; /*< [us] Sender time since its boot.*/
 uint32_t boot_id; /*<  Random id of this boot of the sender (a new one after a reboot or clock reset).*/
 uint32_t rx_accepted; /*<  Frames accepted by the sender so far.*/
 uint32_t rx_rejected; /*<  Frames rejected by the sender so far.*/
 uint8_t role; /*<  0: board, 1: PC bridge.*/
 uint8_t split; /*<  0: plant split, 1: controller split.*/
} mavlink_rwbr_link_heartbeat_t;

#define MAVLINK_MSG_ID_RWBR_LINK_HEARTBEAT_LEN 22
#define MAVLINK_MSG_ID_RWBR_LINK_HEARTBEAT_MIN_LEN 22
#define MAVLINK_MSG_ID_51004_LEN 22
#define MAVLINK_MSG_ID_51004_MIN_LEN 22

#define MAVLINK_MSG_ID_RWBR_LINK_HEARTBEAT_CRC 7
#define MAVLINK_MSG_ID_51004_CRC 7



#if MAVLINK_COMMAND_24BIT
#define MAVLINK_MESSAGE_INFO_RWBR_LINK_HEARTBEAT { \
    51004, \
    "RWBR_LINK_HEARTBEAT", \
    6, \
    {  { "t_us", NULL, MAVLINK_TYPE_UINT64_T, 0, 0, offsetof(mavlink_rwbr_link_heartbeat_t, t_us) }, \
         { "boot_id", NULL, MAVLINK_TYPE_UINT32_T, 0, 8, offsetof(mavlink_rwbr_link_heartbeat_t, boot_id) }, \
         { "rx_accepted", NULL, MAVLINK_TYPE_UINT32_T, 0, 12, offsetof(mavlink_rwbr_link_heartbeat_t, rx_accepted) }, \
         { "rx_rejected", NULL, MAVLINK_TYPE_UINT32_T, 0, 16, offsetof(mavlink_rwbr_link_heartbeat_t, rx_rejected) }, \
         { "role", NULL, MAVLINK_TYPE_UINT8_T, 0, 20, offsetof(mavlink_rwbr_link_heartbeat_t, role) }, \
         { "split", NULL, MAVLINK_TYPE_UINT8_T, 0, 21, offsetof(mavlink_rwbr_link_heartbeat_t, split) }, \
         } \
}
#else
#define MAVLINK_MESSAGE_INFO_RWBR_LINK_HEARTBEAT { \
    "RWBR_LINK_HEARTBEAT", \
    6, \
    {  { "t_us", NULL, MAVLINK_TYPE_UINT64_T, 0, 0, offsetof(mavlink_rwbr_link_heartbeat_t, t_us) }, \
         { "boot_id", NULL, MAVLINK_TYPE_UINT32_T, 0, 8, offsetof(mavlink_rwbr_link_heartbeat_t, boot_id) }, \
         { "rx_accepted", NULL, MAVLINK_TYPE_UINT32_T, 0, 12, offsetof(mavlink_rwbr_link_heartbeat_t, rx_accepted) }, \
         { "rx_rejected", NULL, MAVLINK_TYPE_UINT32_T, 0, 16, offsetof(mavlink_rwbr_link_heartbeat_t, rx_rejected) }, \
         { "role", NULL, MAVLINK_TYPE_UINT8_T, 0, 20, offsetof(mavlink_rwbr_link_heartbeat_t, role) }, \
         { "split", NULL, MAVLINK_TYPE_UINT8_T, 0, 21, offsetof(mavlink_rwbr_link_heartbeat_t, split) }, \
         } \
}
#endif

/**
 * @brief Pack a rwbr_link_heartbeat message
 * @param system_id ID of this system
 * @param component_id ID of this component (e.g. 200 for IMU)
 * @param msg The MAVLink message to compress the data into
 *
 * @param t_us [us] Sender time since its boot.
 * @param boot_id  Random id of this boot of the sender (a new one after a reboot or clock reset).
 * @param rx_accepted  Frames accepted by the sender so far.
 * @param rx_rejected  Frames rejected by the sender so far.
 * @param role  0: board, 1: PC bridge.
 * @param split  0: plant split, 1: controller split.
 * @return length of the message in bytes (excluding serial stream start sign)
 */
static inline uint16_t mavlink_msg_rwbr_link_heartbeat_pack(uint8_t system_id, uint8_t component_id, mavlink_message_t* msg,
                               uint64_t t_us, uint32_t boot_id, uint32_t rx_accepted, uint32_t rx_rejected, uint8_t role, uint8_t split)
{
#if MAVLINK_NEED_BYTE_SWAP || !MAVLINK_ALIGNED_FIELDS
    char buf[MAVLINK_MSG_ID_RWBR_LINK_HEARTBEAT_LEN];
    _mav_put_uint64_t(buf, 0, t_us);
    _mav_put_uint32_t(buf, 8, boot_id);
    _mav_put_uint32_t(buf, 12, rx_accepted);
    _mav_put_uint32_t(buf, 16, rx_rejected);
    _mav_put_uint8_t(buf, 20, role);
    _mav_put_uint8_t(buf, 21, split);

        memcpy(_MAV_PAYLOAD_NON_CONST(msg), buf, MAVLINK_MSG_ID_RWBR_LINK_HEARTBEAT_LEN);
#else
    mavlink_rwbr_link_heartbeat_t packet;
    packet.t_us = t_us;
    packet.boot_id = boot_id;
    packet.rx_accepted = rx_accepted;
    packet.rx_rejected = rx_rejected;
    packet.role = role;
    packet.split = split;

        memcpy(_MAV_PAYLOAD_NON_CONST(msg), &packet, MAVLINK_MSG_ID_RWBR_LINK_HEARTBEAT_LEN);
#endif

    msg->msgid = MAVLINK_MSG_ID_RWBR_LINK_HEARTBEAT;
    return mavlink_finalize_message(msg, system_id, component_id, MAVLINK_MSG_ID_RWBR_LINK_HEARTBEAT_MIN_LEN, MAVLINK_MSG_ID_RWBR_LINK_HEARTBEAT_LEN, MAVLINK_MSG_ID_RWBR_LINK_HEARTBEAT_CRC);
}

/**
 * @brief Pack a rwbr_link_heartbeat message
 * @param system_id ID of this system
 * @param component_id ID of this component (e.g. 200 for IMU)
 * @param status MAVLink status structure
 * @param msg The MAVLink message to compress the data into
 *
 * @param t_us [us] Sender time since its boot.
 * @param boot_id  Random id of this boot of the sender (a new one after a reboot or clock reset).
 * @param rx_accepted  Frames accepted by the sender so far.
 * @param rx_rejected  Frames rejected by the sender so far.
 * @param role  0: board, 1: PC bridge.
 * @param split  0: plant split, 1: controller split.
 * @return length of the message in bytes (excluding serial stream start sign)
 */
static inline uint16_t mavlink_msg_rwbr_link_heartbeat_pack_status(uint8_t system_id, uint8_t component_id, mavlink_status_t *_status, mavlink_message_t* msg,
                               uint64_t t_us, uint32_t boot_id, uint32_t rx_accepted, uint32_t rx_rejected, uint8_t role, uint8_t split)
{
#if MAVLINK_NEED_BYTE_SWAP || !MAVLINK_ALIGNED_FIELDS
    char buf[MAVLINK_MSG_ID_RWBR_LINK_HEARTBEAT_LEN];
    _mav_put_uint64_t(buf, 0, t_us);
    _mav_put_uint32_t(buf, 8, boot_id);
    _mav_put_uint32_t(buf, 12, rx_accepted);
    _mav_put_uint32_t(buf, 16, rx_rejected);
    _mav_put_uint8_t(buf, 20, role);
    _mav_put_uint8_t(buf, 21, split);

        memcpy(_MAV_PAYLOAD_NON_CONST(msg), buf, MAVLINK_MSG_ID_RWBR_LINK_HEARTBEAT_LEN);
#else
    mavlink_rwbr_link_heartbeat_t packet;
    packet.t_us = t_us;
    packet.boot_id = boot_id;
    packet.rx_accepted = rx_accepted;
    packet.rx_rejected = rx_rejected;
    packet.role = role;
    packet.split = split;

        memcpy(_MAV_PAYLOAD_NON_CONST(msg), &packet, MAVLINK_MSG_ID_RWBR_LINK_HEARTBEAT_LEN);
#endif

    msg->msgid = MAVLINK_MSG_ID_RWBR_LINK_HEARTBEAT;
#if MAVLINK_CRC_EXTRA
    return mavlink_finalize_message_buffer(msg, system_id, component_id, _status, MAVLINK_MSG_ID_RWBR_LINK_HEARTBEAT_MIN_LEN, MAVLINK_MSG_ID_RWBR_LINK_HEARTBEAT_LEN, MAVLINK_MSG_ID_RWBR_LINK_HEARTBEAT_CRC);
#else
    return mavlink_finalize_message_buffer(msg, system_id, component_id, _status, MAVLINK_MSG_ID_RWBR_LINK_HEARTBEAT_MIN_LEN, MAVLINK_MSG_ID_RWBR_LINK_HEARTBEAT_LEN);
#endif
}

/**
 * @brief Pack a rwbr_link_heartbeat message on a channel
 * @param system_id ID of this system
 * @param component_id ID of this component (e.g. 200 for IMU)
 * @param chan The MAVLink channel this message will be sent over
 * @param msg The MAVLink message to compress the data into
 * @param t_us [us] Sender time since its boot.
 * @param boot_id  Random id of this boot of the sender (a new one after a reboot or clock reset).
 * @param rx_accepted  Frames accepted by the sender so far.
 * @param rx_rejected  Frames rejected by the sender so far.
 * @param role  0: board, 1: PC bridge.
 * @param split  0: plant split, 1: controller split.
 * @return length of the message in bytes (excluding serial stream start sign)
 */
static inline uint16_t mavlink_msg_rwbr_link_heartbeat_pack_chan(uint8_t system_id, uint8_t component_id, uint8_t chan,
                               mavlink_message_t* msg,
                                   uint64_t t_us,uint32_t boot_id,uint32_t rx_accepted,uint32_t rx_rejected,uint8_t role,uint8_t split)
{
#if MAVLINK_NEED_BYTE_SWAP || !MAVLINK_ALIGNED_FIELDS
    char buf[MAVLINK_MSG_ID_RWBR_LINK_HEARTBEAT_LEN];
    _mav_put_uint64_t(buf, 0, t_us);
    _mav_put_uint32_t(buf, 8, boot_id);
    _mav_put_uint32_t(buf, 12, rx_accepted);
    _mav_put_uint32_t(buf, 16, rx_rejected);
    _mav_put_uint8_t(buf, 20, role);
    _mav_put_uint8_t(buf, 21, split);

        memcpy(_MAV_PAYLOAD_NON_CONST(msg), buf, MAVLINK_MSG_ID_RWBR_LINK_HEARTBEAT_LEN);
#else
    mavlink_rwbr_link_heartbeat_t packet;
    packet.t_us = t_us;
    packet.boot_id = boot_id;
    packet.rx_accepted = rx_accepted;
    packet.rx_rejected = rx_rejected;
    packet.role = role;
    packet.split = split;

        memcpy(_MAV_PAYLOAD_NON_CONST(msg), &packet, MAVLINK_MSG_ID_RWBR_LINK_HEARTBEAT_LEN);
#endif

    msg->msgid = MAVLINK_MSG_ID_RWBR_LINK_HEARTBEAT;
    return mavlink_finalize_message_chan(msg, system_id, component_id, chan, MAVLINK_MSG_ID_RWBR_LINK_HEARTBEAT_MIN_LEN, MAVLINK_MSG_ID_RWBR_LINK_HEARTBEAT_LEN, MAVLINK_MSG_ID_RWBR_LINK_HEARTBEAT_CRC);
}

/**
 * @brief Encode a rwbr_link_heartbeat struct
 *
 * @param system_id ID of this system
 * @param component_id ID of this component (e.g. 200 for IMU)
 * @param msg The MAVLink message to compress the data into
 * @param rwbr_link_heartbeat C-struct to read the message contents from
 */
static inline uint16_t mavlink_msg_rwbr_link_heartbeat_encode(uint8_t system_id, uint8_t component_id, mavlink_message_t* msg, const mavlink_rwbr_link_heartbeat_t* rwbr_link_heartbeat)
{
    return mavlink_msg_rwbr_link_heartbeat_pack(system_id, component_id, msg, rwbr_link_heartbeat->t_us, rwbr_link_heartbeat->boot_id, rwbr_link_heartbeat->rx_accepted, rwbr_link_heartbeat->rx_rejected, rwbr_link_heartbeat->role, rwbr_link_heartbeat->split);
}

/**
 * @brief Encode a rwbr_link_heartbeat struct on a channel
 *
 * @param system_id ID of this system
 * @param component_id ID of this component (e.g. 200 for IMU)
 * @param chan The MAVLink channel this message will be sent over
 * @param msg The MAVLink message to compress the data into
 * @param rwbr_link_heartbeat C-struct to read the message contents from
 */
static inline uint16_t mavlink_msg_rwbr_link_heartbeat_encode_chan(uint8_t system_id, uint8_t component_id, uint8_t chan, mavlink_message_t* msg, const mavlink_rwbr_link_heartbeat_t* rwbr_link_heartbeat)
{
    return mavlink_msg_rwbr_link_heartbeat_pack_chan(system_id, component_id, chan, msg, rwbr_link_heartbeat->t_us, rwbr_link_heartbeat->boot_id, rwbr_link_heartbeat->rx_accepted, rwbr_link_heartbeat->rx_rejected, rwbr_link_heartbeat->role, rwbr_link_heartbeat->split);
}

/**
 * @brief Encode a rwbr_link_heartbeat struct with provided status structure
 *
 * @param system_id ID of this system
 * @param component_id ID of this component (e.g. 200 for IMU)
 * @param status MAVLink status structure
 * @param msg The MAVLink message to compress the data into
 * @param rwbr_link_heartbeat C-struct to read the message contents from
 */
static inline uint16_t mavlink_msg_rwbr_link_heartbeat_encode_status(uint8_t system_id, uint8_t component_id, mavlink_status_t* _status, mavlink_message_t* msg, const mavlink_rwbr_link_heartbeat_t* rwbr_link_heartbeat)
{
    return mavlink_msg_rwbr_link_heartbeat_pack_status(system_id, component_id, _status, msg,  rwbr_link_heartbeat->t_us, rwbr_link_heartbeat->boot_id, rwbr_link_heartbeat->rx_accepted, rwbr_link_heartbeat->rx_rejected, rwbr_link_heartbeat->role, rwbr_link_heartbeat->split);
}

/**
 * @brief Send a rwbr_link_heartbeat message
 * @param chan MAVLink channel to send the message
 *
 * @param t_us [us] Sender time since its boot.
 * @param boot_id  Random id of this boot of the sender (a new one after a reboot or clock reset).
 * @param rx_accepted  Frames accepted by the sender so far.
 * @param rx_rejected  Frames rejected by the sender so far.
 * @param role  0: board, 1: PC bridge.
 * @param split  0: plant split, 1: controller split.
 */
#ifdef MAVLINK_USE_CONVENIENCE_FUNCTIONS

static inline void mavlink_msg_rwbr_link_heartbeat_send(mavlink_channel_t chan, uint64_t t_us, uint32_t boot_id, uint32_t rx_accepted, uint32_t rx_rejected, uint8_t role, uint8_t split)
{
#if MAVLINK_NEED_BYTE_SWAP || !MAVLINK_ALIGNED_FIELDS
    char buf[MAVLINK_MSG_ID_RWBR_LINK_HEARTBEAT_LEN];
    _mav_put_uint64_t(buf, 0, t_us);
    _mav_put_uint32_t(buf, 8, boot_id);
    _mav_put_uint32_t(buf, 12, rx_accepted);
    _mav_put_uint32_t(buf, 16, rx_rejected);
    _mav_put_uint8_t(buf, 20, role);
    _mav_put_uint8_t(buf, 21, split);

    _mav_finalize_message_chan_send(chan, MAVLINK_MSG_ID_RWBR_LINK_HEARTBEAT, buf, MAVLINK_MSG_ID_RWBR_LINK_HEARTBEAT_MIN_LEN, MAVLINK_MSG_ID_RWBR_LINK_HEARTBEAT_LEN, MAVLINK_MSG_ID_RWBR_LINK_HEARTBEAT_CRC);
#else
    mavlink_rwbr_link_heartbeat_t packet;
    packet.t_us = t_us;
    packet.boot_id = boot_id;
    packet.rx_accepted = rx_accepted;
    packet.rx_rejected = rx_rejected;
    packet.role = role;
    packet.split = split;

    _mav_finalize_message_chan_send(chan, MAVLINK_MSG_ID_RWBR_LINK_HEARTBEAT, (const char *)&packet, MAVLINK_MSG_ID_RWBR_LINK_HEARTBEAT_MIN_LEN, MAVLINK_MSG_ID_RWBR_LINK_HEARTBEAT_LEN, MAVLINK_MSG_ID_RWBR_LINK_HEARTBEAT_CRC);
#endif
}

/**
 * @brief Send a rwbr_link_heartbeat message
 * @param chan MAVLink channel to send the message
 * @param struct The MAVLink struct to serialize
 */
static inline void mavlink_msg_rwbr_link_heartbeat_send_struct(mavlink_channel_t chan, const mavlink_rwbr_link_heartbeat_t* rwbr_link_heartbeat)
{
#if MAVLINK_NEED_BYTE_SWAP || !MAVLINK_ALIGNED_FIELDS
    mavlink_msg_rwbr_link_heartbeat_send(chan, rwbr_link_heartbeat->t_us, rwbr_link_heartbeat->boot_id, rwbr_link_heartbeat->rx_accepted, rwbr_link_heartbeat->rx_rejected, rwbr_link_heartbeat->role, rwbr_link_heartbeat->split);
#else
    _mav_finalize_message_chan_send(chan, MAVLINK_MSG_ID_RWBR_LINK_HEARTBEAT, (const char *)rwbr_link_heartbeat, MAVLINK_MSG_ID_RWBR_LINK_HEARTBEAT_MIN_LEN, MAVLINK_MSG_ID_RWBR_LINK_HEARTBEAT_LEN, MAVLINK_MSG_ID_RWBR_LINK_HEARTBEAT_CRC);
#endif
}

#if MAVLINK_MSG_ID_RWBR_LINK_HEARTBEAT_LEN <= MAVLINK_MAX_PAYLOAD_LEN
/*
  This variant of _send() can be used to save stack space by reusing
  memory from the receive buffer.  The caller provides a
  mavlink_message_t which is the size of a full mavlink message. This
  is usually the receive buffer for the channel, and allows a reply to an
  incoming message with minimum stack space usage.
 */
static inline void mavlink_msg_rwbr_link_heartbeat_send_buf(mavlink_message_t *msgbuf, mavlink_channel_t chan,  uint64_t t_us, uint32_t boot_id, uint32_t rx_accepted, uint32_t rx_rejected, uint8_t role, uint8_t split)
{
#if MAVLINK_NEED_BYTE_SWAP || !MAVLINK_ALIGNED_FIELDS
    char *buf = (char *)msgbuf;
    _mav_put_uint64_t(buf, 0, t_us);
    _mav_put_uint32_t(buf, 8, boot_id);
    _mav_put_uint32_t(buf, 12, rx_accepted);
    _mav_put_uint32_t(buf, 16, rx_rejected);
    _mav_put_uint8_t(buf, 20, role);
    _mav_put_uint8_t(buf, 21, split);

    _mav_finalize_message_chan_send(chan, MAVLINK_MSG_ID_RWBR_LINK_HEARTBEAT, buf, MAVLINK_MSG_ID_RWBR_LINK_HEARTBEAT_MIN_LEN, MAVLINK_MSG_ID_RWBR_LINK_HEARTBEAT_LEN, MAVLINK_MSG_ID_RWBR_LINK_HEARTBEAT_CRC);
#else
    mavlink_rwbr_link_heartbeat_t *packet = (mavlink_rwbr_link_heartbeat_t *)msgbuf;
    packet->t_us = t_us;
    packet->boot_id = boot_id;
    packet->rx_accepted = rx_accepted;
    packet->rx_rejected = rx_rejected;
    packet->role = role;
    packet->split = split;

    _mav_finalize_message_chan_send(chan, MAVLINK_MSG_ID_RWBR_LINK_HEARTBEAT, (const char *)packet, MAVLINK_MSG_ID_RWBR_LINK_HEARTBEAT_MIN_LEN, MAVLINK_MSG_ID_RWBR_LINK_HEARTBEAT_LEN, MAVLINK_MSG_ID_RWBR_LINK_HEARTBEAT_CRC);
#endif
}
#endif

#endif

// MESSAGE RWBR_LINK_HEARTBEAT UNPACKING


/**
 * @brief Get field t_us from rwbr_link_heartbeat message
 *
 * @return [us] Sender time since its boot.
 */
static inline uint64_t mavlink_msg_rwbr_link_heartbeat_get_t_us(const mavlink_message_t* msg)
{
    return _MAV_RETURN_uint64_t(msg,  0);
}

/**
 * @brief Get field boot_id from rwbr_link_heartbeat message
 *
 * @return  Random id of this boot of the sender (a new one after a reboot or clock reset).
 */
static inline uint32_t mavlink_msg_rwbr_link_heartbeat_get_boot_id(const mavlink_message_t* msg)
{
    return _MAV_RETURN_uint32_t(msg,  8);
}

/**
 * @brief Get field rx_accepted from rwbr_link_heartbeat message
 *
 * @return  Frames accepted by the sender so far.
 */
static inline uint32_t mavlink_msg_rwbr_link_heartbeat_get_rx_accepted(const mavlink_message_t* msg)
{
    return _MAV_RETURN_uint32_t(msg,  12);
}

/**
 * @brief Get field rx_rejected from rwbr_link_heartbeat message
 *
 * @return  Frames rejected by the sender so far.
 */
static inline uint32_t mavlink_msg_rwbr_link_heartbeat_get_rx_rejected(const mavlink_message_t* msg)
{
    return _MAV_RETURN_uint32_t(msg,  16);
}

/**
 * @brief Get field role from rwbr_link_heartbeat message
 *
 * @return  0: board, 1: PC bridge.
 */
static inline uint8_t mavlink_msg_rwbr_link_heartbeat_get_role(const mavlink_message_t* msg)
{
    return _MAV_RETURN_uint8_t(msg,  20);
}

/**
 * @brief Get field split from rwbr_link_heartbeat message
 *
 * @return  0: plant split, 1: controller split.
 */
static inline uint8_t mavlink_msg_rwbr_link_heartbeat_get_split(const mavlink_message_t* msg)
{
    return _MAV_RETURN_uint8_t(msg,  21);
}

/**
 * @brief Decode a rwbr_link_heartbeat message into a struct
 *
 * @param msg The message to decode
 * @param rwbr_link_heartbeat C-struct to decode the message contents into
 */
static inline void mavlink_msg_rwbr_link_heartbeat_decode(const mavlink_message_t* msg, mavlink_rwbr_link_heartbeat_t* rwbr_link_heartbeat)
{
#if MAVLINK_NEED_BYTE_SWAP || !MAVLINK_ALIGNED_FIELDS
    rwbr_link_heartbeat->t_us = mavlink_msg_rwbr_link_heartbeat_get_t_us(msg);
    rwbr_link_heartbeat->boot_id = mavlink_msg_rwbr_link_heartbeat_get_boot_id(msg);
    rwbr_link_heartbeat->rx_accepted = mavlink_msg_rwbr_link_heartbeat_get_rx_accepted(msg);
    rwbr_link_heartbeat->rx_rejected = mavlink_msg_rwbr_link_heartbeat_get_rx_rejected(msg);
    rwbr_link_heartbeat->role = mavlink_msg_rwbr_link_heartbeat_get_role(msg);
    rwbr_link_heartbeat->split = mavlink_msg_rwbr_link_heartbeat_get_split(msg);
#else
        uint8_t len = msg->len < MAVLINK_MSG_ID_RWBR_LINK_HEARTBEAT_LEN? msg->len : MAVLINK_MSG_ID_RWBR_LINK_HEARTBEAT_LEN;
        memset(rwbr_link_heartbeat, 0, MAVLINK_MSG_ID_RWBR_LINK_HEARTBEAT_LEN);
    memcpy(rwbr_link_heartbeat, _MAV_PAYLOAD(msg), len);
#endif
}
