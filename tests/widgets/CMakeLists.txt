# GUI tests (QtTest, offscreen).
