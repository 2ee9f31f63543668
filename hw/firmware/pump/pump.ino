// InkStudio ink pump: Arduino Uno (ATmega328P, 16 MHz) driving a peristaltic pump through a
// MOSFET/driver on pin D9 (OC1A, ~1 kHz PWM). GRBL-style protocol at 115200 8N1, see
// pump_parser.h and docs/hardware.md. Written against avr-libc only (no Arduino core calls),
// so it builds with the Arduino IDE (this main() replaces the core's) and with Debian's
// avr-g++:  avr-g++ -mmcu=atmega328p -DF_CPU=16000000UL -Os -x c++ pump.ino -x none pump_parser.cpp
#include <avr/interrupt.h>
#include <avr/io.h>
#include <avr/wdt.h>
#include <stdint.h>

#include "pump_parser.h"

namespace {

volatile uint32_t g_ms = 0;
volatile uint8_t g_rx[128];
volatile uint8_t g_rx_head = 0;
volatile uint8_t g_rx_tail = 0;

uint32_t millis_now() {
  uint8_t s = SREG;
  cli();
  const uint32_t m = g_ms;
  SREG = s;
  return m;
}

void uart_write(void*, const char* text) {
  for (const char* p = text; *p; ++p) {
    while (!(UCSR0A & (1 << UDRE0))) {
    }
    UDR0 = static_cast<uint8_t>(*p);
  }
}

void set_pwm(uint8_t duty) {
  if (duty == 0) {
    TCCR1A &= static_cast<uint8_t>(~(1 << COM1A1));  // disconnect: the pin is a plain low output
    PORTB &= static_cast<uint8_t>(~(1 << PB1));
  } else {
    OCR1A = duty;
    TCCR1A |= (1 << COM1A1);
  }
}

void hardware_init() {
  DDRB |= (1 << PB1);  // D9 output, low
  PORTB &= static_cast<uint8_t>(~(1 << PB1));
  TCCR1A = (1 << WGM10);  // fast PWM 8-bit, clk/64
  TCCR1B = (1 << WGM12) | (1 << CS11) | (1 << CS10);
  TCCR0A = (1 << WGM01);  // CTC, clk/64, 250 counts: 1 ms tick
  TCCR0B = (1 << CS01) | (1 << CS00);
  OCR0A = 249;
  TIMSK0 = (1 << OCIE0A);
  UCSR0A = (1 << U2X0);  // 115200 baud: UBRR 16 with double speed (2.1% error, as the Uno core)
  UBRR0 = 16;
  UCSR0B = (1 << RXEN0) | (1 << TXEN0) | (1 << RXCIE0);
  UCSR0C = (1 << UCSZ01) | (1 << UCSZ00);
}

}  // namespace

ISR(TIMER0_COMPA_vect) {
  ++g_ms;
}

ISR(USART_RX_vect) {
  const uint8_t c = UDR0;
  const uint8_t next = static_cast<uint8_t>((g_rx_head + 1) & 127);
  if (next != g_rx_tail) {  // a full buffer drops the byte, as GRBL does
    g_rx[g_rx_head] = c;
    g_rx_head = next;
  }
}

int main() {
  MCUSR = 0;
  wdt_disable();
  hardware_init();
  sei();
  wdt_enable(WDTO_250MS);  // a hung loop resets the board, and a reset means pump off
  inkpump::PumpParser parser(uart_write, nullptr);
  parser.reset();
  for (;;) {
    wdt_reset();
    while (g_rx_tail != g_rx_head) {
      const char c = static_cast<char>(g_rx[g_rx_tail]);
      g_rx_tail = static_cast<uint8_t>((g_rx_tail + 1) & 127);
      parser.feed(c, millis_now());
    }
    parser.tick(millis_now());
    set_pwm(parser.pwm());
  }
}
