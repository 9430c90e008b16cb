# placeholder: indexer
