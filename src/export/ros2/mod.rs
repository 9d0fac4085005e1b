//! ROS 2 messages for the files robotics tools read: the message types we write ([`msg`]),
//! their `ros2msg` definitions as `ros2 bag record` stores them, and CDR, the byte encoding of
//! ROS 2 messages ([`cdr`]). The walk's MCAP recording (`export/mcap.rs`) and the path's
//! nav_msgs YAML (`export/path.rs`) are made of these.

pub mod cdr;
pub mod msg;
