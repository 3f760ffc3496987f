/* Stand-in for Arduino.h (see ../README.md): not an Arduino core header. */
#ifndef ARDUINO_STUB_H
#define ARDUINO_STUB_H
#include <stdint.h>
#include <string.h>
unsigned long millis(void);
class HardwareSerial
{
  public:
    void begin(unsigned long baud);
    int printf(const char *fmt, ...) __attribute__((format(printf, 2, 3)));
    void print(const char *s);
    void print(char c);
    void print(long v);
    void println(const char *s);
};
extern HardwareSerial Serial;
#endif
