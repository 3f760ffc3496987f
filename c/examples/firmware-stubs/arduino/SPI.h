/* Stand-in for the Arduino SPI library header (see ../README.md). */
#ifndef SPI_STUB_H
#define SPI_STUB_H
class SPIClass
{
  public:
    void begin();
};
extern SPIClass SPI;
#endif
