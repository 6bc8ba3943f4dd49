/* main() for a plain avr-gcc build of the sketch (compiled as C++ like the Arduino core's
 * main.cpp); the Arduino IDE supplies its own. */
void setup(void);
void loop(void);

int main(void) {
    setup();
    for (;;) {
        loop();
    }
}
