# placeholder: recognizer
