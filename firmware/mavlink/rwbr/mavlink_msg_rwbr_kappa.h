#pragma once
// MESSAGE RWBR_KAPPA PACKING

#include <stdint.h>

#define MAVLINK_MSG_ID_RWBR_KAPPA 51003


typedef struct __mavlink_rwbr_kappa_t {
 uint64_t stamp_t_us; /*< [us] Board time of the telemetry sample it was computed from.*/
 double d_alpha1; /*<  kappa[0] (double: K's bounds are exact).*/
 double d_beta1; /*<  kappa[1].*/
 double horizon; /*< [s] Validity horizon after the stamp.*/
 uint32_t boot_id; /*<  Boot id of that sample.*/
} mavlink_rwbr_kappa_t;

#define MAVLINK_MSG_ID_RWBR_KAPPA_LEN 36
#define MAVLINK_MSG_ID_RWBR_KAPPA_MIN_LEN 36
#define MAVLINK_MSG_ID_51003_LEN 36
#define MAVLINK_MSG_ID_51003_MIN_LEN 36

#define MAVLINK_MSG_ID_RWBR_KAPPA_CRC 63
#define MAVLINK_MSG_ID_51003_CRC 63



#if MAVLINK_COMMAND_24BIT
#define MAVLINK_MESSAGE_INFO_RWBR_KAPPA { \
    51003, \
    "RWBR_KAPPA", \
    5, \
    {  { "stamp_t_us", NULL, MAVLINK_TYPE_UINT64_T, 0, 0, offsetof(mavlink_rwbr_kappa_t, stamp_t_us) }, \
         { "boot_id", NULL, MAVLINK_TYPE_UINT32_T, 0, 32, offsetof(mavlink_rwbr_kappa_t, boot_id) }, \
         { "d_alpha1", NULL, MAVLINK_TYPE_DOUBLE, 0, 8, offsetof(mavlink_rwbr_kappa_t, d_alpha1) }, \
         { "d_beta1", NULL, MAVLINK_TYPE_DOUBLE, 0, 16, offsetof(mavlink_rwbr_kappa_t, d_beta1) }, \
         { "horizon", NULL, MAVLINK_TYPE_DOUBLE, 0, 24, offsetof(mavlink_rwbr_kappa_t, horizon) }, \
         } \
}
#else
#define MAVLINK_MESSAGE_INFO_RWBR_KAPPA { \
    "RWBR_KAPPA", \
    5, \
    {  { "stamp_t_us", NULL, MAVLINK_TYPE_UINT64_T, 0, 0, offsetof(mavlink_rwbr_kappa_t, stamp_t_us) }, \
         { "boot_id", NULL, MAVLINK_TYPE_UINT32_T, 0, 32, offsetof(mavlink_rwbr_kappa_t, boot_id) }, \
         { "d_alpha1", NULL, MAVLINK_TYPE_DOUBLE, 0, 8, offsetof(mavlink_rwbr_kappa_t, d_alpha1) }, \
         { "d_beta1", NULL, MAVLINK_TYPE_DOUBLE, 0, 16, offsetof(mavlink_rwbr_kappa_t, d_beta1) }, \
         { "horizon", NULL, MAVLINK_TYPE_DOUBLE, 0, 24, offsetof(mavlink_rwbr_kappa_t, horizon) }, \
         } \
}
#endif

/**
 * @brief Pack a rwbr_kappa message
 * @param system_id ID of this system
 * @param component_id ID of this component (e.g. 200 for IMU)
 * @param msg The MAVLink message to compress the data into
 *
 * @param stamp_t_us [us] Board time of the telemetry sample it was computed from.
 * @param boot_id  Boot id of that sample.
 * @param d_alpha1  kappa[0] (double: K's bounds are exact).
 * @param d_beta1  kappa[1].
 * @param horizon [s] Validity horizon after the stamp.
 * @return length of the message in bytes (excluding serial stream start sign)
 */
static inline uint16_t mavlink_msg_rwbr_kappa_pack(uint8_t system_id, uint8_t component_id, mavlink_message_t* msg,
                               uint64_t stamp_t_us, uint32_t boot_id, double d_alpha1, double d_beta1, double horizon)
{
#if MAVLINK_NEED_BYTE_SWAP || !MAVLINK_ALIGNED_FIELDS
    char buf[MAVLINK_MSG_ID_RWBR_KAPPA_LEN];
    _mav_put_uint64_t(buf, 0, stamp_t_us);
    _mav_put_double(buf, 8, d_alpha1);
    _mav_put_double(buf, 16, d_beta1);
    _mav_put_double(buf, 24, horizon);
    _mav_put_uint32_t(buf, 32, boot_id);

        memcpy(_MAV_PAYLOAD_NON_CONST(msg), buf, MAVLINK_MSG_ID_RWBR_KAPPA_LEN);
#else
    mavlink_rwbr_kappa_t packet;
    packet.stamp_t_us = stamp_t_us;
    packet.d_alpha1 = d_alpha1;
    packet.d_beta1 = d_beta1;
    packet.horizon = horizon;
    packet.boot_id = boot_id;

        memcpy(_MAV_PAYLOAD_NON_CONST(msg), &packet, MAVLINK_MSG_ID_RWBR_KAPPA_LEN);
#endif

    msg->msgid = MAVLINK_MSG_ID_RWBR_KAPPA;
    return mavlink_finalize_message(msg, system_id, component_id, MAVLINK_MSG_ID_RWBR_KAPPA_MIN_LEN, MAVLINK_MSG_ID_RWBR_KAPPA_LEN, MAVLINK_MSG_ID_RWBR_KAPPA_CRC);
}

/**
 * @brief Pack a rwbr_kappa message
 * @param system_id ID of this system
 * @param component_id ID of this component (e.g. 200 for IMU)
 * @param status MAVLink status structure
 * @param msg The MAVLink message to compress the data into
 *
 * @param stamp_t_us [us] Board time of the telemetry sample it was computed from.
 * @param boot_id  Boot id of that sample.
 * @param d_alpha1  kappa[0] (double: K's bounds are exact).
 * @param d_beta1  kappa[1].
 * @param horizon [s] Validity horizon after the stamp.
 * @return length of the message in bytes (excluding serial stream start sign)
 */
static inline uint16_t mavlink_msg_rwbr_kappa_pack_status(uint8_t system_id, uint8_t component_id, mavlink_status_t *_status, mavlink_message_t* msg,
                               uint64_t stamp_t_us, uint32_t boot_id, double d_alpha1, double d_beta1, double horizon)
{
#if MAVLINK_NEED_BYTE_SWAP || !MAVLINK_ALIGNED_FIELDS
    char buf[MAVLINK_MSG_ID_RWBR_KAPPA_LEN];
    _mav_put_uint64_t(buf, 0, stamp_t_us);
    _mav_put_double(buf, 8, d_alpha1);
    _mav_put_double(buf, 16, d_beta1);
    _mav_put_double(buf, 24, horizon);
    _mav_put_uint32_t(buf, 32, boot_id);

        memcpy(_MAV_PAYLOAD_NON_CONST(msg), buf, MAVLINK_MSG_ID_RWBR_KAPPA_LEN);
#else
    mavlink_rwbr_kappa_t packet;
    packet.stamp_t_us = stamp_t_us;
    packet.d_alpha1 = d_alpha1;
    packet.d_beta1 = d_beta1;
    packet.horizon = horizon;
    packet.boot_id = boot_id;

        memcpy(_MAV_PAYLOAD_NON_CONST(msg), &packet, MAVLINK_MSG_ID_RWBR_KAPPA_LEN);
#endif

    msg->msgid = MAVLINK_MSG_ID_RWBR_KAPPA;
#if MAVLINK_CRC_EXTRA
    return mavlink_finalize_message_buffer(msg, system_id, component_id, _status, MAVLINK_MSG_ID_RWBR_KAPPA_MIN_LEN, MAVLINK_MSG_ID_RWBR_KAPPA_LEN, MAVLINK_MSG_ID_RWBR_KAPPA_CRC);
#else
    return mavlink_finalize_message_buffer(msg, system_id, component_id, _status, MAVLINK_MSG_ID_RWBR_KAPPA_MIN_LEN, MAVLINK_MSG_ID_RWBR_KAPPA_LEN);
#endif
}

/**
 * @brief Pack a rwbr_kappa message on a channel
 * @param system_id ID of this system
 * @param component_id ID of this component (e.g. 200 for IMU)
 * @param chan The MAVLink channel this message will be sent over
 * @param msg The MAVLink message to compress the data into
 * @param stamp_t_us [us] Board time of the telemetry sample it was computed from.
 * @param boot_id  Boot id of that sample.
 * @param d_alpha1  kappa[0] (double: K's bounds are exact).
 * @param d_beta1  kappa[1].
 * @param horizon [s] Validity horizon after the stamp.
 * @return length of the message in bytes (excluding serial stream start sign)
 */
static inline uint16_t mavlink_msg_rwbr_kappa_pack_chan(uint8_t system_id, uint8_t component_id, uint8_t chan,
                               mavlink_message_t* msg,
                                   uint64_t stamp_t_us,uint32_t boot_id,double d_alpha1,double d_beta1,double horizon)
{
#if MAVLINK_NEED_BYTE_SWAP || !MAVLINK_ALIGNED_FIELDS
    char buf[MAVLINK_MSG_ID_RWBR_KAPPA_LEN];
    _mav_put_uint64_t(buf, 0, stamp_t_us);
    _mav_put_double(buf, 8, d_alpha1);
    _mav_put_double(buf, 16, d_beta1);
    _mav_put_double(buf, 24, horizon);
    _mav_put_uint32_t(buf, 32, boot_id);

        memcpy(_MAV_PAYLOAD_NON_CONST(msg), buf, MAVLINK_MSG_ID_RWBR_KAPPA_LEN);
#else
    mavlink_rwbr_kappa_t packet;
    packet.stamp_t_us = stamp_t_us;
    packet.d_alpha1 = d_alpha1;
    packet.d_beta1 = d_beta1;
    packet.horizon = horizon;
    packet.boot_id = boot_id;

        memcpy(_MAV_PAYLOAD_NON_CONST(msg), &packet, MAVLINK_MSG_ID_RWBR_KAPPA_LEN);
#endif

    msg->msgid = MAVLINK_MSG_ID_RWBR_KAPPA;
    return mavlink_finalize_message_chan(msg, system_id, component_id, chan, MAVLINK_MSG_ID_RWBR_KAPPA_MIN_LEN, MAVLINK_MSG_ID_RWBR_KAPPA_LEN, MAVLINK_MSG_ID_RWBR_KAPPA_CRC);
}

/**
 * @brief Encode a rwbr_kappa struct
 *
 * @param system_id ID of this system
 * @param component_id ID of this component (e.g. 200 for IMU)
 * @param msg The MAVLink message to compress the data into
 * @param rwbr_kappa C-struct to read the message contents from
 */
static inline uint16_t mavlink_msg_rwbr_kappa_encode(uint8_t system_id, uint8_t component_id, mavlink_message_t* msg, const mavlink_rwbr_kappa_t* rwbr_kappa)
{
    return mavlink_msg_rwbr_kappa_pack(system_id, component_id, msg, rwbr_kappa->stamp_t_us, rwbr_kappa->boot_id, rwbr_kappa->d_alpha1, rwbr_kappa->d_beta1, rwbr_kappa->horizon);
}

/**
 * @brief Encode a rwbr_kappa struct on a channel
 *
 * @param system_id ID of this system
 * @param component_id ID of this component (e.g. 200 for IMU)
 * @param chan The MAVLink channel this message will be sent over
 * @param msg The MAVLink message to compress the data into
 * @param rwbr_kappa C-struct to read the message contents from
 */
static inline uint16_t mavlink_msg_rwbr_kappa_encode_chan(uint8_t system_id, uint8_t component_id, uint8_t chan, mavlink_message_t* msg, const mavlink_rwbr_kappa_t* rwbr_kappa)
{
    return mavlink_msg_rwbr_kappa_pack_chan(system_id, component_id, chan, msg, rwbr_kappa->stamp_t_us, rwbr_kappa->boot_id, rwbr_kappa->d_alpha1, rwbr_kappa->d_beta1, rwbr_kappa->horizon);
}

/**
 * @brief Encode a rwbr_kappa struct with provided status structure
 *
 * @param system_id ID of this system
 * @param component_id ID of this component (e.g. 200 for IMU)
 * @param status MAVLink status structure
 * @param msg The MAVLink message to compress the data into
 * @param rwbr_kappa C-struct to read the message contents from
 */
static inline uint16_t mavlink_msg_rwbr_kappa_encode_status(uint8_t system_id, uint8_t component_id, mavlink_status_t* _status, mavlink_message_t* msg, const mavlink_rwbr_kappa_t* rwbr_kappa)
{
    return mavlink_msg_rwbr_kappa_pack_status(system_id, component_id, _status, msg,  rwbr_kappa->stamp_t_us, rwbr_kappa->boot_id, rwbr_kappa->d_alpha1, rwbr_kappa->d_beta1, rwbr_kappa->horizon);
}

/**
 * @brief Send a rwbr_kappa message
 * @param chan MAVLink channel to send the message
 *
 * @param stamp_t_us [us] Board time of the telemetry sample it was computed from.
 * @param boot_id  Boot id of that sample.
 * @param d_alpha1  kappa[0] (double: K's bounds are exact).
 * @param d_beta1  kappa[1].
 * @param horizon [s] Validity horizon after the stamp.
 */
#ifdef MAVLINK_USE_CONVENIENCE_FUNCTIONS

static inline void mavlink_msg_rwbr_kappa_send(mavlink_channel_t chan, uint64_t stamp_t_us, uint32_t boot_id, double d_alpha1, double d_beta1, double horizon)
{
#if MAVLINK_NEED_BYTE_SWAP || !MAVLINK_ALIGNED_FIELDS
    char buf[MAVLINK_MSG_ID_RWBR_KAPPA_LEN];
    _mav_put_uint64_t(buf, 0, stamp_t_us);
    _mav_put_double(buf, 8, d_alpha1);
    _mav_put_double(buf, 16, d_beta1);
    _mav_put_double(buf, 24, horizon);
    _mav_put_uint32_t(buf, 32, boot_id);

    _mav_finalize_message_chan_send(chan, MAVLINK_MSG_ID_RWBR_KAPPA, buf, MAVLINK_MSG_ID_RWBR_KAPPA_MIN_LEN, MAVLINK_MSG_ID_RWBR_KAPPA_LEN, MAVLINK_MSG_ID_RWBR_KAPPA_CRC);
#else
    mavlink_rwbr_kappa_t packet;
    packet.stamp_t_us = stamp_t_us;
    packet.d_alpha1 = d_alpha1;
    packet.d_beta1 = d_beta1;
    packet.horizon = horizon;
    packet.boot_id = boot_id;

    _mav_finalize_message_chan_send(chan, MAVLINK_MSG_ID_RWBR_KAPPA, (const char *)&packet, MAVLINK_MSG_ID_RWBR_KAPPA_MIN_LEN, MAVLINK_MSG_ID_RWBR_KAPPA_LEN, MAVLINK_MSG_ID_RWBR_KAPPA_CRC);
#endif
}

/**
 * @brief Send a rwbr_kappa message
 * @param chan MAVLink channel to send the message
 * @param struct The MAVLink struct to serialize
 */
static inline void mavlink_msg_rwbr_kappa_send_struct(mavlink_channel_t chan, const mavlink_rwbr_kappa_t* rwbr_kappa)
{
#if MAVLINK_NEED_BYTE_SWAP || !MAVLINK_ALIGNED_FIELDS
    mavlink_msg_rwbr_kappa_send(chan, rwbr_kappa->stamp_t_us, rwbr_kappa->boot_id, rwbr_kappa->d_alpha1, rwbr_kappa->d_beta1, rwbr_kappa->horizon);
#else
    _mav_finalize_message_chan_send(chan, MAVLINK_MSG_ID_RWBR_KAPPA, (const char *)rwbr_kappa, MAVLINK_MSG_ID_RWBR_KAPPA_MIN_LEN, MAVLINK_MSG_ID_RWBR_KAPPA_LEN, MAVLINK_MSG_ID_RWBR_KAPPA_CRC);
#endif
}

#if MAVLINK_MSG_ID_RWBR_KAPPA_LEN <= MAVLINK_MAX_PAYLOAD_LEN
/*
  This variant of _send() can be used to save stack space by reusing
  memory from the receive buffer.  The caller provides a
  mavlink_message_t which is the size of a full mavlink message. This
  is usually the receive buffer for the channel, and allows a reply to an
  incoming message with minimum stack space usage.
 */
static inline void mavlink_msg_rwbr_kappa_send_buf(mavlink_message_t *msgbuf, mavlink_channel_t chan,  uint64_t stamp_t_us, uint32_t boot_id, double d_alpha1, double d_beta1, double horizon)
{
#if MAVLINK_NEED_BYTE_SWAP || !MAVLINK_ALIGNED_FIELDS
    char *buf = (char *)msgbuf;
    _mav_put_uint64_t(buf, 0, stamp_t_us);
    _mav_put_double(buf, 8, d_alpha1);
    _mav_put_double(buf, 16, d_beta1);
    _mav_put_double(buf, 24, horizon);
    _mav_put_uint32_t(buf, 32, boot_id);

    _mav_finalize_message_chan_send(chan, MAVLINK_MSG_ID_RWBR_KAPPA, buf, MAVLINK_MSG_ID_RWBR_KAPPA_MIN_LEN, MAVLINK_MSG_ID_RWBR_KAPPA_LEN, MAVLINK_MSG_ID_RWBR_KAPPA_CRC);
#else
    mavlink_rwbr_kappa_t *packet = (mavlink_rwbr_kappa_t *)msgbuf;
    packet->stamp_t_us = stamp_t_us;
    packet->d_alpha1 = d_alpha1;
    packet->d_beta1 = d_beta1;
    packet->horizon = horizon;
    packet->boot_id = boot_id;

    _mav_finalize_message_chan_send(chan, MAVLINK_MSG_ID_RWBR_KAPPA, (const char *)packet, MAVLINK_MSG_ID_RWBR_KAPPA_MIN_LEN, MAVLINK_MSG_ID_RWBR_KAPPA_LEN, MAVLINK_MSG_ID_RWBR_KAPPA_CRC);
#endif
}
#endif

#endif

// MESSAGE RWBR_KAPPA UNPACKING


/**
 * @brief Get field stamp_t_us from rwbr_kappa message
 *
 * @return [us] Board time of the telemetry sample it was computed from.
 */
static inline uint64_t mavlink_msg_rwbr_kappa_get_stamp_t_us(const mavlink_message_t* msg)
{
    return _MAV_RETURN_uint64_t(msg,  0);
}

/**
 * @brief Get field boot_id from rwbr_kappa message
 *
 * @return  Boot id of that sample.
 */
static inline uint32_t mavlink_msg_rwbr_kappa_get_boot_id(const mavlink_message_t* msg)
{
    return _MAV_RETURN_uint32_t(msg,  32);
}

/**
 * @brief Get field d_alpha1 from rwbr_kappa message
 *
 * @return  kappa[0] (double: K's bounds are exact).
 */
static inline double mavlink_msg_rwbr_kappa_get_d_alpha1(const mavlink_message_t* msg)
{
    return _MAV_RETURN_double(msg,  8);
}

/**
 * @brief Get field d_beta1 from rwbr_kappa message
 *
 * @return  kappa[1].
 */
static inline double mavlink_msg_rwbr_kappa_get_d_beta1(const mavlink_message_t* msg)
{
    return _MAV_RETURN_double(msg,  16);
}

/**
 * @brief Get field horizon from rwbr_kappa message
 *
 * @return [s] Validity horizon after the stamp.
 */
static inline double mavlink_msg_rwbr_kappa_get_horizon(const mavlink_message_t* msg)
{
    return _MAV_RETURN_double(msg,  24);
}

/**
 * @brief Decode a rwbr_kappa message into a struct
 *
 * @param msg The message to decode
 * @param rwbr_kappa C-struct to decode the message contents into
 */
static inline void mavlink_msg_rwbr_kappa_decode(const mavlink_message_t* msg, mavlink_rwbr_kappa_t* rwbr_kappa)
{
#if MAVLINK_NEED_BYTE_SWAP || !MAVLINK_ALIGNED_FIELDS
    rwbr_kappa->stamp_t_us = mavlink_msg_rwbr_kappa_get_stamp_t_us(msg);
    rwbr_kappa->d_alpha1 = mavlink_msg_rwbr_kappa_get_d_alpha1(msg);
    rwbr_kappa->d_beta1 = mavlink_msg_rwbr_kappa_get_d_beta1(msg);
    rwbr_kappa->horizon = mavlink_msg_rwbr_kappa_get_horizon(msg);
    rwbr_kappa->boot_id = mavlink_msg_rwbr_kappa_get_boot_id(msg);
#else
        uint8_t len = msg->len < MAVLINK_MSG_ID_RWBR_KAPPA_LEN? msg->len : MAVLINK_MSG_ID_RWBR_KAPPA_LEN;
        memset(rwbr_kappa, 0, MAVLINK_MSG_ID_RWBR_KAPPA_LEN);
    memcpy(rwbr_kappa, _MAV_PAYLOAD(msg), len);
#endif
}
