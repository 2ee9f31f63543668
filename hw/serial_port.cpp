#include "hw/serial_port.h"

#include <filesystem>

namespace ink::hw {

std::string serial_port_name(const std::string& path) {
  std::error_code ec;
  const bool local = path.find('/') == std::string::npos && std::filesystem::exists(path, ec) &&
                     !std::filesystem::exists("/dev/" + path, ec);
  return local ? std::filesystem::absolute(path, ec).string() : path;
}

std::unique_ptr<QSerialPort> open_serial(const std::string& path, int baud, std::string* error) {
  auto p = std::make_unique<QSerialPort>();
  p->setPortName(QString::fromStdString(serial_port_name(path)));
  p->setBaudRate(baud);
  p->setDataBits(QSerialPort::Data8);
  p->setParity(QSerialPort::NoParity);
  p->setStopBits(QSerialPort::OneStop);
  p->setFlowControl(QSerialPort::NoFlowControl);
  if (!p->open(QIODevice::ReadWrite)) {
    if (error) *error = path + ": " + p->errorString().toStdString();
    return nullptr;
  }
  return p;
}

}  // namespace ink::hw
