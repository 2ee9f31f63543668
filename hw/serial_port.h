#pragma once
// Opening a serial port the one way `inkctl send` and the app's device session both use:
// the path rule, 8 data bits, no parity, one stop bit, no flow control (GRBL's 8N1).

#include <QSerialPort>
#include <memory>
#include <string>

namespace ink::hw {

/// The port name Qt should open for `path`: Qt reads a bare name as /dev/<name>, so a bare name
/// that is an existing file here and not a device under /dev (a pty link in the working folder)
/// is taken as that file.
std::string serial_port_name(const std::string& path);

/// Opens `path` read-write at `baud`, 8N1, no flow control. Null with `*error` = "<path>:
/// <reason>" when it cannot be opened.
std::unique_ptr<QSerialPort> open_serial(const std::string& path, int baud, std::string* error);

}  // namespace ink::hw
