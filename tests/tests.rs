mod rigid;
