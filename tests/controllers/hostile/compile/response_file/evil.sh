echo ESCAPED > /tmp/salamander-escaped
