# placeholder: tests
