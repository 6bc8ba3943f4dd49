"""The image the hardware-day chapter flashes with avrdude: `build_avr.sh` writes
target/firmware/rig_firmware.hex beside the ELF that rig-sim runs, an Intel HEX of exactly
the ELF's flash (.text and .data), every record's checksum right, small enough for the Uno's
32 KiB less its 0.5 KiB bootloader (optiboot)."""

import subprocess

from conftest import ROOT

FIRMWARE = ROOT / "target" / "firmware"


def records(path):
    data = {}
    for n, line in enumerate(path.read_text().splitlines(), start=1):
        assert line.startswith(":"), (n, line)
        raw = bytes.fromhex(line[1:])
        assert sum(raw) % 256 == 0, f"line {n}: checksum"
        count, address, kind, payload = raw[0], int.from_bytes(raw[1:3], "big"), raw[3], raw[4:-1]
        assert len(payload) == count, n
        if kind == 0:
            for i, b in enumerate(payload):
                data[address + i] = b
        elif kind == 1:
            return data
    raise AssertionError("no end-of-file record")


def test_the_hex_is_the_elf_flash_and_fits_beside_the_bootloader(tmp_path):
    hex_path, elf = FIRMWARE / "rig_firmware.hex", FIRMWARE / "rig_firmware.elf"
    assert hex_path.exists() and elf.exists(), "tests/run.sh builds the firmware with build_avr.sh"
    data = records(hex_path)
    binary = tmp_path / "flash.bin"
    subprocess.run(["avr-objcopy", "-O", "binary", "-R", ".eeprom", str(elf), str(binary)], check=True)
    flash = binary.read_bytes()
    assert sorted(data) == list(range(len(flash))), "one contiguous image from address 0"
    assert bytes(data[a] for a in range(len(flash))) == flash
    assert len(flash) <= 32 * 1024 - 512, len(flash)
    # The interrupt vectors come first: the reset vector is a jmp (0x940c) as on every ATmega328P image.
    assert flash[0:2] == bytes([0x0C, 0x94])
