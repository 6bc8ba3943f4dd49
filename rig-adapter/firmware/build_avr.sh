#!/usr/bin/env bash
# Compiles the sketch for the ATmega328P with avr-gcc and avr-libc (Debian gcc-avr,
# avr-libc), as the Arduino IDE would: the .ino as C++, the protocol as C, plus a main().
# Compile-time settings: -DESC_3D=1 for bidirectional ESCs (EXTRA_CFLAGS="-DESC_3D=1").
set -euo pipefail
out=${1:-$(mktemp -d)}
# The output folder may be relative to the caller and may not exist yet.
mkdir -p "$out"
out=$(cd "$out" && pwd)
cd "$(dirname "$0")"
# shellcheck disable=SC2206 # EXTRA_CFLAGS is a list of flags, split on purpose.
flags=(-mmcu=atmega328p -DF_CPU=16000000UL -Os -Wall -Wextra -Werror -Irig_firmware ${EXTRA_CFLAGS:-})
avr-gcc "${flags[@]}" -std=c99 -c rig_firmware/rig_protocol.c -o "$out/rig_protocol.o"
avr-g++ "${flags[@]}" -x c++ -c avr_main.c -o "$out/avr_main.o"
avr-g++ "${flags[@]}" -x c++ -fno-exceptions -c rig_firmware/rig_firmware.ino -o "$out/rig_firmware.o"
avr-gcc -mmcu=atmega328p -Os "$out"/*.o -o "$out/rig_firmware.elf"
# The image avrdude flashes (Intel HEX of the flash: .text and .data, no .eeprom).
avr-objcopy -O ihex -R .eeprom "$out/rig_firmware.elf" "$out/rig_firmware.hex"
avr-size "$out/rig_firmware.elf"
echo "firmware built: $out/rig_firmware.elf, and $out/rig_firmware.hex to flash"
