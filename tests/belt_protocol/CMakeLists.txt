# belt protocol tests
