key: "unterminated
