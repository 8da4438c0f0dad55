"""Positions: character offsets <-> line/column in each encoding and flat UTF-16 offsets."""
from xabsl.lang.positions import Encoding, Position, TextPositions


def test_flat_offsets_convert_between_code_points_and_utf16():
    text = "a\U0001F600b\U0001F600c"
    positions = TextPositions(text)
    assert [positions.to_utf16(i) for i in range(len(text) + 1)] == [0, 1, 3, 4, 6, 7]
    assert [positions.from_utf16(u) for u in (0, 1, 3, 4, 6, 7)] == [0, 1, 2, 3, 4, 5]
    plain = TextPositions("option x {}")
    assert plain.to_utf16(5) == 5 and plain.from_utf16(5) == 5


def test_columns_count_the_units_of_each_encoding():
    text = "x\n\u00e9\U0001F600y"   # é: 2 UTF-8 bytes, 1 UTF-16 unit; the emoji: 4 bytes, 2 units
    offset_of_y = text.index("y")
    assert TextPositions(text, Encoding.UTF32).position(offset_of_y) == Position(1, 2)
    assert TextPositions(text, Encoding.UTF16).position(offset_of_y) == Position(1, 3)
    assert TextPositions(text, "utf-8").position(offset_of_y) == Position(1, 6)
    for encoding in Encoding:
        positions = TextPositions(text, encoding)
        assert all(positions.offset(positions.position(i)) == i for i in range(len(text) + 1))


def test_positions_past_the_end_clamp():
    positions = TextPositions("ab\ncd")
    assert positions.offset(Position(0, 99)) == 2
    assert positions.offset(Position(9, 0)) == 5
    assert positions.position(99) == Position(1, 2)
